// pamg-bench coarse-locality: what the numbering of the coarse levels costs the cycle's
// kernels (docs/solver.md, "Session 11: the coarse numbering"). On one matrix, one hierarchy
// per --numbering (HierarchyParams::coarse_numbering) and, beside them, the first-row
// hierarchy's own level matrices permuted by reverse Cuthill-McKee alone ("first-row+rcm-perm":
// the same entries in another order, so the order's effect without the aggregation's). Per
// level: the locality of the gathers (mean |i - j|, new 64-byte lines of x per entry, the share
// beyond 4096 rows) and the CPU time per entry of the float product (spmv_dots without inner
// products) and of a forward Gauss-Seidel sweep on float values, best of --repeats with the
// variants alternating in one process; then per hierarchy a BiCGSTAB solve (b = 1, 1e-8):
// iterations and CPU seconds.
//   OMP_NUM_THREADS=1 pamg-bench coarse-locality --matrix /tmp/pamg_seed_1e6.petsc
//       --csv bench/results/coarse_locality_seed.csv
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "pamg/coarse_numbering.hpp"
#include "pamg/cycle_kernels.hpp"
#include "pamg/error.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/io.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/krylov.hpp"
#include "pamg/params.hpp"
#include "subcommands.hpp"

namespace pamg::bench {
namespace {

struct Options {
  std::string matrix, numbering = "first-row,rcm", csv, commit;
  long long n = 0;  // without --matrix: the 2D 5-point Poisson matrix of about n rows
  int repeats = 7;
  bool solve = true;
};

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string num(double v) {
  return std::isfinite(v) ? fmt::format("{:.6g}", v) : "nan";
}

// One level's matrix as the cycle reads it: float values, 1/a_ii, its block colouring.
struct LevelCase {
  std::string variant;
  int level = 0;
  CsrMatrix a;
  std::vector<float> val32;
  std::vector<double> inv_diag, x, y, b;
  SmootherBlocks blocks;
  double spmv_cpu = INFINITY, sweep_cpu = INFINITY;
};

LevelCase make_case(const std::string& variant, int level, CsrMatrix a, int block_rows) {
  LevelCase c;
  c.variant = variant;
  c.level = level;
  c.a = std::move(a);
  const std::size_t n = c.a.rows;
  c.val32.assign(c.a.val.begin(), c.a.val.end());
  c.inv_diag.assign(n, 0.0);
  for (index_t i = 0; i < c.a.rows; ++i)
    for (offset_t k = c.a.row_ptr[i]; k < c.a.row_ptr[i + 1]; ++k)
      if (c.a.col[k] == i) c.inv_diag[i] = 1.0 / c.a.val[k];
  c.x.assign(n, 0.0);
  c.y.assign(n, 0.0);
  c.b.assign(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) c.x[i] = std::sin(0.37 * static_cast<double>(i));
  c.blocks = color_blocks(c.a.view(), block_rows);
  return c;
}

int run(const Options& o) {
  const Machine m = describe_machine(o.commit);
  if (o.matrix.empty() && o.n <= 0) throw Error("coarse-locality: give --matrix FILE or --n ROWS");
  const CsrMatrix a =
      o.matrix.empty() ? std::move(make_problem("poisson2d", o.n).a) : read_matrix(o.matrix);
  const std::vector<std::string> names = split_list(o.numbering);
  if (names.empty()) throw Error("coarse-locality: --numbering names no numbering");
  const Params params;
  std::vector<std::unique_ptr<Hierarchy>> hs;
  std::vector<double> setup_cpu;
  for (const std::string& name : names) {
    HierarchyParams hp = params.hierarchy;
    hp.coarse_numbering = parse_coarse_numbering(name);
    const double c0 = cpu_now();
    hs.push_back(std::make_unique<Hierarchy>(a.view(), hp));
    setup_cpu.push_back(cpu_now() - c0);
  }
  // The cases: every level of every hierarchy, and the first hierarchy's coarse levels
  // permuted by RCM alone.
  std::vector<LevelCase> cases;
  const int br = params.cycle.smoother_block_rows;
  for (std::size_t h = 0; h < hs.size(); ++h)
    for (int k = 0; k < hs[h]->num_levels(); ++k)
      cases.push_back(make_case(names[h], k, copy(hs[h]->level(k).a.view()), br));
  for (int k = 1; k < hs[0]->num_levels(); ++k) {
    const CsrView l = hs[0]->level(k).a.view();
    cases.push_back(make_case(names[0] + "+rcm-perm", k,
                              permute_symmetric(l, coarse_order(l, CoarseNumbering::rcm)), br));
  }
  for (int r = 0; r < o.repeats; ++r)
    for (LevelCase& c : cases) {
      // Small levels run several times per measurement, so that the clock resolves them.
      const int inner =
          static_cast<int>(std::max<offset_t>(1, 4000000 / std::max<offset_t>(1, c.a.nnz())));
      double c0 = cpu_now();
      for (int q = 0; q < inner; ++q) spmv_dots(c.a.view(), c.val32, c.x, c.y, {}, nullptr);
      c.spmv_cpu = std::min(c.spmv_cpu, (cpu_now() - c0) / inner);
      c0 = cpu_now();
      for (int q = 0; q < inner; ++q)
        gauss_seidel_forward(c.a.view(), c.val32, c.inv_diag, c.b, c.x, c.blocks);
      c.sweep_cpu = std::min(c.sweep_cpu, (cpu_now() - c0) / inner);
    }
  CsvComments comments = machine_comments("pamg-bench coarse-locality", m);
  comments.push_back(
      {"matrix", o.matrix.empty() ? "poisson2d, " + std::to_string(a.rows) + " rows" : o.matrix});
  CsvWriter csv(o.csv, comments,
                {"variant", "level", "rows", "nnz", "colors", "mean_offset", "lines_per_entry",
                 "far_fraction", "spmv_cpu_ns_per_entry", "sweep_cpu_ns_per_entry", "setup_cpu_s",
                 "iterations", "relative_residual", "solve_cpu_s"});
  // The solves, alternating the hierarchies.
  std::vector<int> its(hs.size(), 0);
  std::vector<double> res(hs.size(), 0), solve_cpu(hs.size(), INFINITY);
  if (o.solve)
    for (int r = 0; r < 2; ++r)
      for (std::size_t h = 0; h < hs.size(); ++h) {
        KCycle kc(*hs[h], params.cycle);
        std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);
        SolveReport rep;
        const double c0 = cpu_now();
        krylov_solve(a.view(), kc, b, x, params.krylov, rep);
        solve_cpu[h] = std::min(solve_cpu[h], cpu_now() - c0);
        its[h] = rep.iterations;
        res[h] = rep.relative_residual;
      }
  for (const LevelCase& c : cases) {
    const GatherLocality g = gather_locality(c.a.view());
    std::size_t h = 0;
    while (h < names.size() && names[h] != c.variant) ++h;
    const bool whole = h < names.size();
    const double e = static_cast<double>(c.a.nnz());
    csv.row({c.variant, std::to_string(c.level), std::to_string(c.a.rows),
             std::to_string(c.a.nnz()), std::to_string(c.blocks.color_ptr.size() - 1),
             num(g.mean_offset), num(g.lines_per_entry), num(g.far_fraction),
             num(1e9 * c.spmv_cpu / e), num(1e9 * c.sweep_cpu / e), whole ? num(setup_cpu[h]) : "",
             whole && o.solve ? std::to_string(its[h]) : "", whole && o.solve ? num(res[h]) : "",
             whole && o.solve ? num(solve_cpu[h]) : ""});
    fmt::print(
        "{:>20} L{} {:>8} rows {:>9} nnz: offset {:>9.1f} lines/entry {:.3f} far {:.3f}"
        " | spmv {:.2f} ns/entry sweep {:.2f} ns/entry\n",
        c.variant, c.level, c.a.rows, c.a.nnz(), g.mean_offset, g.lines_per_entry, g.far_fraction,
        1e9 * c.spmv_cpu / e, 1e9 * c.sweep_cpu / e);
  }
  for (std::size_t h = 0; h < hs.size(); ++h)
    fmt::print("{:>20}: setup {:.3f} s CPU, {} iterations, residual {:.3e}, solve {:.3f} s CPU\n",
               names[h], setup_cpu[h], its[h], res[h], solve_cpu[h]);
  fmt::print("wrote {}\n", o.csv);
  return 0;
}

}  // namespace

void add_coarse_locality(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "coarse-locality",
      "gather locality and per-entry cost of each level under coarse numberings");
  sub->add_option("--matrix", o->matrix, "matrix file (Matrix Market or PETSc)");
  sub->add_option("--n", o->n, "without --matrix: 2D 5-point Poisson of about this many rows");
  sub->add_option("--numbering", o->numbering,
                  "comma list of coarse numberings: first-row, centroid, rcm")
      ->capture_default_str();
  sub->add_option("--repeats", o->repeats, "timed runs per level; the fastest is kept")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_flag("!--no-solve", o->solve, "skip the BiCGSTAB solves");
  sub->add_option("--csv", o->csv, "output CSV")->required();
  sub->add_option("--commit", o->commit, "commit for the CSV header (default: configure time)");
  sub->callback([o, &exit_code] { exit_code = run(*o); });
}

}  // namespace pamg::bench
