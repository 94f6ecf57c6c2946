// pamg-bench suite: PA-AMG against BoomerAMG (in BiCGSTAB and in PCG) and Eigen's BiCGSTAB +
// ILUT on a spread of problem families (particle matrices from pamg::particles, grid matrices
// from pamg::gallery), at the sizes asked for. b = 1, x0 = 0, every solver judged on the
// relative residual ||b - A x|| / ||b|| recomputed here from the x it returns. One CSV row per
// family, size and solver (best of the repeats by total time), the fine-level SpMV time of the
// same run beside it so that setup and solve read as SpMV-equivalents. The repeats alternate:
// each round runs every solver once, so that a change of the machine's load between rounds hits
// all of them alike. The process CPU seconds of setup and solve are recorded beside the wall
// ones: on a shared machine at 1 thread they are the time a solver took while it ran (a
// descheduled solver loses wall time, not CPU time), and the best repeat is chosen by them.
//   pamg-bench suite --sizes 100000 --csv bench/results/suite_t1.csv
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "pamg/backend.hpp"
#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/particles/poisson.hpp"
#include "pamg/vector_ops.hpp"
#include "scaling_problems.hpp"
#include "scaling_support.hpp"
#include "subcommands.hpp"

namespace pamg::bench {
namespace {

namespace pp = pamg::particles;

struct SuiteOptions {
  std::string families = "all";
  std::string sizes = "100000";
  std::string solvers = "pa-amg,pa-amg-flex,pa-amg-auto,boomeramg,boomeramg-pcg,eigen-ilut";
  std::string aggregations{to_string(AggregationParams{}.kind)};  // PA-AMG runs once per kind
  int repeats = 1;
  double tolerance = 1e-8;
  int max_iterations = 500;
  double seed_jitter = 0.3;  // the seed's problem: jitter 0.3, re = 2.1 l0
  std::string csv;
  std::string commit;
};

const std::vector<std::string>& family_names() {
  static const std::vector<std::string> names = {
      "mps2d-jitter", "mps2d-random", "mps2d-free-surface", "mps2d-re3.1", "mps3d", "lsmps2d",
      "poisson2d",    "poisson3d",    "aniso-1e-3",         "aniso-1e-2",  "convdiff-pe100",
      "jump-1e4"};
  return names;
}

struct SuiteProblem {
  CsrMatrix a;
  bool symmetric = false;
};

index_t side(long long n, int dim) {
  return static_cast<index_t>(std::llround(std::pow(static_cast<double>(n), 1.0 / dim)));
}

SuiteProblem make_suite_problem(const std::string& family, long long n, double jitter) {
  SuiteProblem out;
  auto particles2d = [&](const std::string& variant) {
    const ScalingVariant v = scaling_variant(variant, 2.1, jitter);
    return std::move(make_scaling_problem(v, n, 1).a);
  };
  if (family == "mps2d-jitter") out.a = particles2d("base");
  else if (family == "mps2d-random") out.a = particles2d("random-close");
  else if (family == "mps2d-free-surface") out.a = particles2d("dirichlet-one-side");
  else if (family == "mps2d-re3.1") out.a = particles2d("radius-3.1");
  else if (family == "lsmps2d") out.a = particles2d("lsmps");
  else if (family == "mps3d") {
    pp::PoissonParams p;
    p.particles = n;
    p.jitter = jitter;
    p.radius = 2.1;
    out.a = std::move(pp::poisson_problem<3>(p).system.a);
  } else if (family == "poisson2d") out.a = gallery::poisson2d(side(n, 2), side(n, 2));
  else if (family == "poisson3d") out.a = gallery::poisson3d(side(n, 3), side(n, 3), side(n, 3));
  else if (family == "aniso-1e-3") out.a = gallery::poisson2d(side(n, 2), side(n, 2), 1e-3);
  else if (family == "aniso-1e-2") out.a = gallery::poisson2d(side(n, 2), side(n, 2), 1e-2);
  else if (family == "convdiff-pe100")
    out.a = gallery::convection_diffusion2d(side(n, 2), side(n, 2), 100);
  else if (family == "jump-1e4") out.a = gallery::jump_poisson2d(side(n, 2), side(n, 2), 1e4);
  else {
    std::string known;
    for (const auto& f : family_names()) known += " " + f;
    throw Error("suite: unknown family '" + family + "' (known:" + known + ")");
  }
  out.symmetric = is_symmetric(out.a.view());
  return out;
}

// "pa-amg-exact:7" -> 7; "pa-amg-exact" -> 6.5 (the bound of the flat runs of session 10).
double exact_bound(const std::string& name) {
  const auto colon = name.find(':');
  if (colon == std::string::npos) return 6.5;
  const std::string s = name.substr(colon + 1);
  std::size_t used = 0;
  double kappa = NAN;
  try {
    kappa = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !(kappa > 1.0))
    throw Error("suite: solver '" + name + "': the bound after 'pa-amg-exact:' must be a number > 1");
  return kappa;
}

// pa-amg: BiCGSTAB around the adaptive K-cycle (the library's default before session 11).
// pa-amg-flex: the flexible outer method, FCG for a symmetric matrix, GCR otherwise.
// pa-amg-auto: what `pamg-solve --precond auto --solver auto` does, the library's default since
// session 11 (docs/solver.md, "Choice by
// size and kind"). pa-amg-fixed: BiCGSTAB with CycleParams::fixed_coefficients (a linear
// cycle). boomeramg-pcg: BoomerAMG in hypre's PCG (symmetric matrices only).
std::unique_ptr<Backend> make_suite_backend(const std::string& name, const SuiteOptions& o,
                                            bool symmetric, AggregationKind aggregation) {
  Params p;
  p.hierarchy.aggregation.kind = aggregation;
  p.krylov.tolerance = o.tolerance;
  p.krylov.max_iterations = o.max_iterations;
  if (name == "pa-amg-flex") {
    p.krylov.method = symmetric ? KrylovMethod::fcg : KrylovMethod::gcr;
    return make_backend("pa-amg", p);
  }
  if (name == "pa-amg-fixed") {  // BiCGSTAB around the K-cycle with fixed coefficients
    p.krylov.method = KrylovMethod::bicgstab;
    p.cycle.fixed_coefficients = true;
    return make_backend("pa-amg", p);
  }
  // pa-amg-exact[:kappa]: session 10's flat BiCGSTAB configuration (docs/solver.md, "BiCGSTAB
  // flatness"): BiCGSTAB around the fixed-coefficient cycle on quality pairing whose unions of
  // two pairs pass AGMG's exact mu(G) check, kappa_bar = 6.5 unless given after the colon.
  if (name == "pa-amg-exact" || name.starts_with("pa-amg-exact:")) {
    p.krylov.method = KrylovMethod::bicgstab;
    p.cycle.fixed_coefficients = true;
    p.hierarchy.aggregation.kind = AggregationKind::quality;
    p.hierarchy.aggregation.exact_quality = true;
    p.hierarchy.aggregation.quality_bound = exact_bound(name);
    return make_backend("pa-amg", p);
  }
  if (name == "pa-amg-auto" || name == "pa-amg-auto-point" || name == "pa-amg-auto-double") {
    p.krylov.method = KrylovMethod::automatic;
    // pa-amg-auto-point: the same with point Gauss-Seidel on every level (no line smoother).
    if (name == "pa-amg-auto-point") p.cycle.line_smoother = false;
    // pa-amg-auto-double: the same with the cycle in double (no float copies of the levels).
    if (name == "pa-amg-auto-double") p.hierarchy.single_precision_cycle = false;
    return make_backend("auto", p);
  }
  if (name == "boomeramg-pcg") {
    p.krylov.method = KrylovMethod::cg;
    return make_backend("boomeramg", p);
  }
  if (name == "eigen-ilut") return make_eigen_ilut_backend(p);
  // pa-amg: PA-AMG/BiCGSTAB with the adaptive cycle, the library's default before session 11
  // (the default is now pa-amg-auto's); BiCGSTAB for none, direct and BoomerAMG as before.
  if (p.krylov.method == KrylovMethod::automatic) p.krylov.method = KrylovMethod::bicgstab;
  return make_backend(name, p);
}

// CPU seconds of this process (all its threads).
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Best of 10 fine-level SpMVs: the unit of the SpMV-equivalent columns.
double spmv_seconds(const CsrView& a) {
  std::vector<double> x(a.rows, 1.0), y(a.rows);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 10; ++k) {
    const auto t = std::chrono::steady_clock::now();
    spmv(a, x, y);
    best = std::min(best, seconds_since(t));
  }
  return best;
}

double relative_residual(const CsrView& a, const std::vector<double>& b,
                         const std::vector<double>& x) {
  std::vector<double> r(b.size());
  residual(a, b, x, r);
  return norm2(r) / norm2(b);
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "nan"; }

std::string load1() {
  std::ifstream in("/proc/loadavg");
  std::string s;
  in >> s;
  return s;
}

int run_suite(const SuiteOptions& o) {
  const Machine m = describe_machine(o.commit);
  std::vector<std::string> families = split_list(o.families);
  if (o.families == "all") families = family_names();
  const std::vector<std::string> solvers = split_list(o.solvers);
  std::vector<AggregationKind> aggregations;
  for (const std::string& k : split_list(o.aggregations)) aggregations.push_back(parse_aggregation(k));
  if (aggregations.empty()) throw Error("suite: --aggregation lists no kind");
  CsvComments comments = machine_comments("suite", m);
  comments.push_back({"tolerance", num(o.tolerance)});
  comments.push_back({"rhs", "b = 1, x0 = 0; relative_residual recomputed by the driver"});
  comments.push_back({"repeats", fmt::format("{} alternating rounds (the run of least total CPU time kept)", o.repeats)});
  CsvWriter csv(o.csv, comments,
                {"family", "rows", "nnz", "symmetric", "solver", "threads", "setup_s", "solve_s",
                 "total_s", "iterations", "relative_residual", "converged", "reason", "levels",
                 "operator_complexity", "spmv_s", "setup_spmv", "solve_spmv_per_iteration",
                 "load1", "aggregation", "setup_cpu_s", "solve_cpu_s", "total_cpu_s"});
  fmt::print("suite: {} | {} cores | OMP threads {} | hypre {} | commit {} | load {}\n", m.cpu,
             m.cores, m.omp_threads, m.hypre, m.commit, m.load);
  int failures = 0;
  for (const std::string& size_text : split_list(o.sizes)) {
    const long long n = std::stoll(size_text);
    for (const std::string& family : families) {
      const SuiteProblem prob = make_suite_problem(family, n, o.seed_jitter);
      const CsrView a = prob.a.view();
      const std::vector<double> b(a.rows, 1.0);
      const double spmv = spmv_seconds(a);
      // The runs of this family: each solver once, PA-AMG once per aggregation kind asked for.
      struct Run {
        std::string solver, aggregation;
        AggregationKind kind = AggregationKind::pairwise;
        SolveReport best;
        double best_cpu = std::numeric_limits<double>::infinity(), best_wall = NAN;
        double setup_cpu = NAN, solve_cpu = NAN, rel = NAN;
        std::string error;
      };
      std::vector<Run> runs;
      for (const std::string& solver : solvers) {
        if (solver == "boomeramg-pcg" && !prob.symmetric) continue;  // PCG needs symmetry
        if (!solver.starts_with("pa-amg")) {
          Run run;
          run.solver = solver;
          runs.push_back(std::move(run));
          continue;
        }
        for (const AggregationKind k : aggregations) {
          Run run;
          run.solver = solver;
          run.aggregation = to_string(k);
          run.kind = k;
          runs.push_back(std::move(run));
        }
      }
      for (int rep = 0; rep < o.repeats; ++rep) {
        for (Run& run : runs) {
          if (!run.error.empty()) continue;
          try {
            auto backend = make_suite_backend(run.solver, o, prob.symmetric, run.kind);
            std::vector<double> x(a.rows, 0.0);
            const double c0 = cpu_seconds();
            backend->setup(a);
            const double c1 = cpu_seconds();
            SolveReport r = backend->solve(b, x);
            const double c2 = cpu_seconds();
            if (c2 - c0 < run.best_cpu) {
              run.best_cpu = c2 - c0;
              run.setup_cpu = c1 - c0;
              run.solve_cpu = c2 - c1;
              run.best_wall = r.setup_seconds + r.solve_seconds;
              run.best = r;
              run.rel = relative_residual(a, b, x);
            }
          } catch (const Error& e) {
            run.error = e.what();
          }
        }
      }
      for (const Run& run : runs) {
        const SolveReport& best = run.best;
        const bool ok = run.error.empty() && run.rel <= o.tolerance;
        if (!ok) ++failures;
        const std::string reason =
            run.error.empty() ? std::string(to_string(best.reason)) : "error: " + run.error;
        csv.row({family, std::to_string(a.rows), std::to_string(a.nnz()),
                 prob.symmetric ? "1" : "0", run.solver, std::to_string(m.omp_threads),
                 num(best.setup_seconds), num(best.solve_seconds), num(run.best_wall),
                 std::to_string(best.iterations), num(run.rel), ok ? "1" : "0", reason,
                 std::to_string(best.hierarchy.levels.size()),
                 num(best.hierarchy.operator_complexity), num(spmv),
                 num(best.setup_seconds / spmv),
                 num(best.iterations > 0 ? best.solve_seconds / spmv / best.iterations : NAN),
                 load1(), run.aggregation, num(run.setup_cpu), num(run.solve_cpu),
                 num(run.best_cpu)});
        fmt::print("{:>20} {:>8} {:>14} {:>8}: {:3d} it  setup {:8.4f}  solve {:8.4f}"
                   "  total {:8.4f} s (cpu {:8.4f})  res {:.2e}  setup {:5.1f} SpMV  {}\n",
                   family, a.rows, run.solver, run.aggregation, best.iterations,
                   best.setup_seconds, best.solve_seconds, run.best_wall, run.best_cpu, run.rel,
                   best.setup_seconds / spmv, ok ? "ok" : reason);
      }
      std::fflush(stdout);
    }
  }
  fmt::print("suite: {} failed solves (not converged to {} on the recomputed residual)\n",
             failures, o.tolerance);
  return failures == 0 ? 0 : 1;
}

}  // namespace

void add_suite(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SuiteOptions>();
  CLI::App* sub = app.add_subcommand(
      "suite", "PA-AMG against BoomerAMG (BiCGSTAB, PCG) and Eigen ILUT on the problem families");
  std::string known;
  for (const auto& f : family_names()) known += (known.empty() ? "" : ",") + f;
  sub->add_option("--families", o->families, "comma list or 'all': " + known)->capture_default_str();
  sub->add_option("--sizes", o->sizes, "comma list of row counts (nearest grid/lattice)")
      ->capture_default_str();
  sub->add_option("--solvers", o->solvers,
                  "pa-amg (BiCGSTAB: the default before session 11), pa-amg-flex (FCG/GCR), pa-amg-fixed (BiCGSTAB, fixed-coefficient cycle), pa-amg-auto (--precond auto --solver auto: the default), pa-amg-auto-point (the same without the line smoother), pa-amg-auto-double (the same with the cycle in double precision), pa-amg-exact[:kappa] (BiCGSTAB, fixed coefficients, quality pairing with the exact check, kappa_bar 6.5 by default), boomeramg, boomeramg-pcg, boomeramg-default, "
                  "eigen-ilut, none, direct")
      ->capture_default_str();
  sub->add_option("--aggregation", o->aggregations,
                  "PA-AMG aggregation kinds, comma list of pairwise, quality (each PA-AMG solver "
                  "runs once per kind; the CSV's aggregation column tells them apart)")
      ->capture_default_str();
  sub->add_option("--repeats", o->repeats,
                  "rounds, each running every solver once; the run of least CPU time is kept")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--tol", o->tolerance, "tolerance on the recomputed relative residual")
      ->capture_default_str();
  sub->add_option("--max-iter", o->max_iterations, "iteration cap")->capture_default_str();
  sub->add_option("--csv", o->csv, "output CSV")->required();
  sub->add_option("--commit", o->commit, "commit for the CSV header (default: configure time)");
  sub->callback([o, &exit_code] { exit_code = run_suite(*o); });
}

}  // namespace pamg::bench
