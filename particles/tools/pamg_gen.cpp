// pamg-gen: writes the particle Poisson test matrices (MPS or LSMPS Laplacian on a perturbed
// lattice or a random layout, Dirichlet boundary) as Matrix Market files, or PETSc binary files
// when the name ends in .petsc or .bin, for pamg-solve and the benchmarks. The matrix has a positive diagonal (it discretises -lap), as the solver expects.
// `pamg-gen grid` writes the grid families of `pamg-bench suite` (pamg::gallery) the same way.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>

#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/io.hpp"
#include "pamg/particles/poisson.hpp"

namespace pp = pamg::particles;

namespace {

struct Options {
  pp::PoissonParams params;
  std::string layout = "perturbed";
  std::string matrix;
  std::string rhs;
  std::string exact;
};

void add_options(CLI::App* sub, Options& o) {
  sub->add_option("--particles,-n", o.params.particles, "unknown particles (10^2 .. 10^7)")
      ->check(CLI::Range(4LL, 200'000'000LL));
  sub->add_option("--layout", o.layout, "perturbed (lattice + jitter) or random (min spacing)")
      ->check(CLI::IsMember({"perturbed", "random"}));
  sub->add_option("--jitter", o.params.jitter, "perturbed lattice: displacement up to J l0/2")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--min-spacing", o.params.min_spacing, "random layout: minimum spacing in l0")
      ->check(CLI::Range(0.0, 0.75));
  sub->add_option("--radius", o.params.radius, "interaction radius re in l0")
      ->check(CLI::Range(1.01, 10.0));
  sub->add_option("--seed", o.params.seed, "random seed");
  sub->add_option("-o,--output", o.matrix, "matrix (.petsc/.bin: PETSc binary, else Matrix Market)")->required();
  sub->add_option("--rhs", o.rhs, "right-hand side (format by extension, as -o)");
  sub->add_option("--exact", o.exact, "manufactured solution (format by extension, as -o)");
}

template <int D>
int run(Options& o, pp::Discretization method) {
  o.params.method = method;
  o.params.layout = pp::parse_layout(o.layout);
  const auto t0 = std::chrono::steady_clock::now();
  const auto prob = pp::poisson_problem<D>(o.params);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  pamg::write_matrix(o.matrix, prob.system.a.view());
  if (!o.rhs.empty()) pamg::write_vector(o.rhs, prob.system.rhs);
  if (!o.exact.empty()) pamg::write_vector(o.exact, prob.exact);
  std::printf("%s: %dD %s Poisson, %s layout, %d unknowns (%d particles with the boundary "
              "layer), %lld nonzeros, l0 = %.4g, re = %.2f l0, generated in %.2f s\n",
              o.matrix.c_str(), D, std::string(pp::to_string(method)).c_str(), o.layout.c_str(),
              prob.system.a.rows, prob.particles.size(), static_cast<long long>(prob.system.a.nnz()),
              prob.l0, o.params.radius, secs);
  return 0;
}

// The suite's grid families on an m x m grid (bench/suite.cpp names them the same way).
struct GridOptions {
  std::string family;
  int side = 0;
  std::string matrix;
};

int run_grid(const GridOptions& g) {
  pamg::CsrMatrix a;
  if (g.family == "poisson2d") a = pamg::gallery::poisson2d(g.side, g.side);
  else if (g.family == "aniso-1e-3") a = pamg::gallery::poisson2d(g.side, g.side, 1e-3);
  else if (g.family == "aniso-1e-2") a = pamg::gallery::poisson2d(g.side, g.side, 1e-2);
  else if (g.family == "convdiff-pe100") a = pamg::gallery::convection_diffusion2d(g.side, g.side, 100);
  else a = pamg::gallery::jump_poisson2d(g.side, g.side, 1e4);  // jump-1e4 (checked by CLI)
  pamg::write_matrix(g.matrix, a.view());
  std::printf("%s: %s on a %d x %d grid, %d rows, %lld nonzeros\n", g.matrix.c_str(),
              g.family.c_str(), g.side, g.side, a.rows, static_cast<long long>(a.nnz()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pamg-gen: particle Poisson test matrices in Matrix Market or PETSc binary format"};
  app.require_subcommand(1);
  Options o;
  auto* mps2 = app.add_subcommand("mps-poisson2d", "2D Poisson, MPS Laplacian (symmetric)");
  auto* mps3 = app.add_subcommand("mps-poisson3d", "3D Poisson, MPS Laplacian (symmetric)");
  auto* ls2 = app.add_subcommand("lsmps-poisson2d", "2D Poisson, LSMPS type-A Laplacian");
  auto* ls3 = app.add_subcommand("lsmps-poisson3d", "3D Poisson, LSMPS type-A Laplacian");
  for (auto* s : {mps2, mps3, ls2, ls3}) add_options(s, o);
  auto* grid = app.add_subcommand("grid", "the grid families of pamg-bench suite (5-point stencils on m x m)");
  GridOptions g;
  grid->add_option("--family", g.family, "grid family")
      ->required()
      ->check(CLI::IsMember({"poisson2d", "aniso-1e-3", "aniso-1e-2", "convdiff-pe100", "jump-1e4"}));
  grid->add_option("--side,-m", g.side, "grid points per side (m^2 rows)")->required()->check(CLI::Range(2, 20000));
  grid->add_option("-o,--output", g.matrix, "matrix (.petsc/.bin: PETSc binary, else Matrix Market)")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    if (grid->parsed()) return run_grid(g);
    if (mps2->parsed()) return run<2>(o, pp::Discretization::mps);
    if (mps3->parsed()) return run<3>(o, pp::Discretization::mps);
    if (ls2->parsed()) return run<2>(o, pp::Discretization::lsmps);
    return run<3>(o, pp::Discretization::lsmps);
  } catch (const pamg::Error& e) {
    std::fprintf(stderr, "pamg-gen: %s\n", e.what());
    return 1;
  }
}
