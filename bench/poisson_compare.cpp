// pamg-bench poisson-compare: the project's main job. Every backend solves the same generated
// Poisson system (same b, x0 = 0, same tolerance on the same recomputed relative residual), and
// the table compares setup, solve and total time against the first solver named.
#include <fmt/core.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "pamg/backend.hpp"
#include "pamg/error.hpp"
#include "pamg/report.hpp"
#include "subcommands.hpp"

namespace pamg::bench {
namespace {

struct Options {
  long long n = 1000000;
  std::string problem = "poisson2d";
#ifdef PAMG_HAVE_HYPRE
  std::string solvers = "pa-amg,boomeramg";
#else
  std::string solvers = "pa-amg,none";
#endif
  int repeats = 1;
  std::string csv;
  int threads = 0;
  double tolerance = 1e-8;
  int max_iterations = 500;
  std::string rhs = "ones";
  std::string commit;
  int verbosity = 0;
};

struct Run {
  std::string solver;
  int repeat = 0;
  SolveReport report;
  double error = std::numeric_limits<double>::quiet_NaN();  // ||x - x*|| / ||x*|| for b = A x*
  double total() const { return report.setup_seconds + report.solve_seconds; }
};

// BoomerAMG's strong threshold depends on the dimension (REFERENCE.md, "AMG and the peers"):
// 0.25 in 2D, 0.5 in 3D. A name with an explicit threshold is kept as given.
std::string resolve(const std::string& solver, const std::string& problem) {
  if (solver == "boomeramg" && problem == "poisson3d") return "boomeramg:0.5";
  return solver;
}

std::string fmt_g(double v) { return fmt::format("{:.6g}", v); }

int run(const Options& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  if (o.repeats < 1) throw Error("--repeats must be >= 1");
  if (o.rhs != "ones" && o.rhs != "a-ones" && o.rhs != "a-random")
    throw Error("--rhs must be ones, a-ones or a-random");

  Params params;
  params.krylov.tolerance = o.tolerance;
  params.krylov.max_iterations = o.max_iterations;
  params.verbosity = o.verbosity;
  params.krylov.method = KrylovMethod::bicgstab;  // the compared method (docs/solver.md tables)

  // Names are checked before the (possibly large) problem is generated.
  std::vector<std::string> names;
  for (const auto& s : split_list(o.solvers)) names.push_back(resolve(s, o.problem));
  if (names.empty()) throw Error("--solvers names no solver");
  for (const auto& name : names) (void)make_backend(name, params);

  const Machine m = describe_machine(o.commit);
  Problem p = make_problem(o.problem, o.n);
  const CsrView a = p.a.view();
  // b = A x* when the exact solution x* is wanted for the error. x* = 1 lies in the range of
  // piecewise-constant prolongation, which favours aggregation AMG (without pre-smoothing one
  // K-cycle solves it exactly), hence b = 1 by default and a random x* as the unbiased choice.
  const bool known_solution = o.rhs != "ones";
  std::vector<double> exact(static_cast<std::size_t>(a.rows), 1.0);
  if (o.rhs == "a-random") {
    std::mt19937_64 gen(20240601);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double& v : exact) v = u(gen);
  }
  std::vector<double> b(exact.size(), 1.0);
  if (known_solution) spmv(a, exact, b);
  double exact_norm = 0.0;
  for (double v : exact) exact_norm += v * v;
  exact_norm = std::sqrt(exact_norm);

  fmt::print("poisson-compare: {} {}^{} = {} rows, {} nonzeros, b = {}, x0 = 0, tol {:g}\n",
             p.name, p.side, p.name == "poisson2d" ? 2 : 3, a.rows, a.nnz(),
             o.rhs == "ones" ? "1" : o.rhs == "a-ones" ? "A*1" : "A*random", o.tolerance);
  fmt::print("machine: {} | {} cores | OMP threads {} | hypre {} | commit {} | {} | load {}\n",
             m.cpu, m.cores, m.omp_threads, m.hypre, m.commit, m.date, m.load);
  std::fflush(stdout);

  std::unique_ptr<CsvWriter> csv;
  if (!o.csv.empty()) {
    csv = std::make_unique<CsvWriter>(
        o.csv,
        [&] {
          CsvComments h = machine_comments("poisson-compare", m);
          h.emplace_back("problem", fmt::format("{} side {} rhs {} tol {:g} max_iter {}", p.name,
                                                p.side, o.rhs, o.tolerance, o.max_iterations));
          return h;
        }(),
        std::vector<std::string>{"problem", "rows", "nnz", "solver", "repeat", "omp_threads",
                                 "levels", "operator_complexity", "grid_complexity",
                                 "memory_bytes", "iterations", "setup_s", "solve_s", "total_s",
                                 "relative_residual", "relative_error", "converged",
                                 "reason"});
  }

  std::vector<Run> best;  // per solver, the repeat with the smallest total time
  bool all_converged = true;
  for (const auto& name : names) {
    auto backend = make_backend(name, params);
    Run best_run;
    for (int r = 0; r < o.repeats; ++r) {
      Run run{name, r, {}, std::numeric_limits<double>::quiet_NaN()};
      std::vector<double> x(b.size(), 0.0);
      backend->setup(a);
      run.report = backend->solve(b, x);
      if (known_solution) {
        double e = 0.0;
        for (std::size_t i = 0; i < x.size(); ++i) e += (x[i] - exact[i]) * (x[i] - exact[i]);
        run.error = std::sqrt(e) / exact_norm;
      }
      all_converged = all_converged && run.report.converged;
      const HierarchyInfo& h = run.report.hierarchy;
      if (csv)
        csv->row({p.name, std::to_string(a.rows), std::to_string(a.nnz()), name,
                  std::to_string(r), std::to_string(m.omp_threads), std::to_string(h.levels.size()),
                  fmt_g(h.operator_complexity), fmt_g(h.grid_complexity),
                  std::to_string(h.memory_bytes), std::to_string(run.report.iterations),
                  fmt_g(run.report.setup_seconds), fmt_g(run.report.solve_seconds),
                  fmt_g(run.total()), fmt_g(run.report.relative_residual), fmt_g(run.error),
                  run.report.converged ? "1" : "0", std::string(to_string(run.report.reason))});
      if (r == 0 || run.total() < best_run.total()) best_run = std::move(run);
    }
    best.push_back(std::move(best_run));
  }

  fmt::print("\n{:<18} {:>9} {:>6} {:>7} {:>6} {:>9} {:>9} {:>9} {:>10} {:>10} {:>8}\n", "solver",
             "rows", "levels", "op.cx", "iters", "setup s", "solve s", "total s", "rel.res",
             "rel.err", "vs 1st");
  for (const Run& r : best) {
    const HierarchyInfo& h = r.report.hierarchy;
    const std::string error = std::isnan(r.error) ? "-" : fmt::format("{:.2e}", r.error);
    fmt::print("{:<18} {:>9} {:>6} {:>7.3f} {:>6} {:>9.3f} {:>9.3f} {:>9.3f} {:>10.2e} {:>10} "
               "{:>8.2f}{}\n",
               r.solver, a.rows, h.levels.size(), h.operator_complexity, r.report.iterations,
               r.report.setup_seconds, r.report.solve_seconds, r.total(),
               r.report.relative_residual, error, r.total() / best.front().total(),
               r.report.converged ? "" : "  NOT CONVERGED (" +
                                             std::string(to_string(r.report.reason)) + ")");
  }
  if (o.repeats > 1) fmt::print("(best of {} repeats by total time)\n", o.repeats);
  fmt::print("'vs 1st' = total time / total time of {}\n", best.front().solver);
  return all_converged ? 0 : 1;
}

}  // namespace

void add_poisson_compare(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "poisson-compare",
      "Solve a generated Poisson problem with each solver backend and compare times.\n"
      "boomeramg runs as boomeramg:0.5 on poisson3d (strong threshold 0.5 in 3D); name\n"
      "boomeramg:<theta> to choose. Exit status 1 when a solve does not converge.");
  sub->add_option("--n", o->n, "Target number of unknowns (grid sqrt(n)^2 or cbrt(n)^3)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--problem", o->problem, "poisson2d (5-point) or poisson3d (7-point)")
      ->capture_default_str()
      ->check(CLI::IsMember({"poisson2d", "poisson3d"}));
  sub->add_option("--solvers", o->solvers,
                  "Comma-separated backends (pa-amg, none, direct, boomeramg, "
                  "boomeramg-default, boomeramg:<theta>); the first is the reference")
      ->capture_default_str();
  sub->add_option("--repeats", o->repeats, "Setup+solve repeats per solver; the best is shown")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--csv", o->csv, "Write every run to this CSV file (machine info in the header)");
  sub->add_option("--threads", o->threads, "OpenMP threads (default: OMP_NUM_THREADS)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--tol", o->tolerance, "Relative residual tolerance")->capture_default_str();
  sub->add_option("--max-iter", o->max_iterations, "Krylov iteration cap")->capture_default_str();
  sub->add_option("--rhs", o->rhs,
                  "ones (b = 1), a-ones (b = A*1) or a-random (b = A*x*, x* uniform in [0,1), "
                  "fixed seed); the last two report the error")
      ->capture_default_str()
      ->check(CLI::IsMember({"ones", "a-ones", "a-random"}));
  sub->add_option("--commit", o->commit, "Commit to record instead of the configure-time one");
  sub->add_option("-v,--verbosity", o->verbosity, "Solver verbosity (0, 1, 2)")->capture_default_str();
  sub->callback([o, &exit_code] { exit_code = run(*o); });
}

}  // namespace pamg::bench
