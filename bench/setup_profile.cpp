// pamg-bench setup-profile: where the PA-AMG setup's time goes, per phase and level, in
// fine-level SpMV-equivalents measured in the same process (issue 12, item 1: "setup at the cost
// of a few solves' worth of SpMV"). Each round sets up pamg::Solver (default parameters, the
// matrix passed as a view) once per thread count, alternating the counts, and measures the
// fine-level double SpMV (best of 10) beside it; the best setup of the rounds is kept per thread
// count with its own SpMV, so load that slows one round slows its SpMV too. The phases are
// HierarchyInfo::setup_profile (the solver's validation and the K-cycle's construction included).
//   OMP_NUM_THREADS=2 pamg-bench setup-profile --matrix seed.petsc --problems poisson2d,poisson3d
//       --n 1000000 --threads 1,2 --repeats 3 --csv bench/results/setup_profile_1e6.csv
#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <ctime>
#include <tuple>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench_common.hpp"
#include "pamg/error.hpp"
#include "pamg/io.hpp"
#include "pamg/solver.hpp"
#include "pamg/vector_ops.hpp"
#include "subcommands.hpp"

namespace pamg::bench {
namespace {

struct SetupProfileOptions {
  std::string matrix, matrix_name, problems = "poisson2d,poisson3d", threads = "1,2", csv, commit;
  // The solver's Krylov method and aggregation: `auto` resolves them as pamg-solve's --solver
  // auto does (quality pairing and the line smoother for a symmetric matrix).
  std::string solver = "bicgstab", aggregation = "auto";
  long long n = 1000000;
  int repeats = 3;
  bool solve = true;
  // Hand the matrix over (Solver(CsrMatrix&&), as pamg-solve does): the copy each round needs is
  // made before the setup's clock starts, and the setup has no copy phase.
  bool hand_over = false;
};

std::string load1() {
  std::ifstream in("/proc/loadavg");
  std::string l;
  in >> l;
  return l;
}

// CPU seconds of the process, all threads.
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The best wall and the best CPU time of `repeats` SpMVs.
std::pair<double, double> best_spmv(const CsrView& a, int repeats) {
  std::vector<double> x(a.cols, 1.0), y(a.rows);
  double best = INFINITY, best_cpu = INFINITY;
  for (int r = 0; r < repeats; ++r) {
    const double c0 = cpu_now();
    const auto t0 = std::chrono::steady_clock::now();
    spmv(a, x, y);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    best_cpu = std::min(best_cpu, cpu_now() - c0);
  }
  return {best, best_cpu};
}

struct Run {
  double setup = INFINITY, spmv = 0, setup_cpu = 0, spmv_cpu = 0;
  std::vector<SetupPhase> phases;
  int iterations = -1;
  double residual = 0;
  long long faults = 0;
  std::size_t memory = 0;  // HierarchyInfo::memory_bytes
};

int run_setup_profile(const SetupProfileOptions& o) {
  const Machine m = describe_machine(o.commit);
  CsvComments comments = machine_comments("pamg-bench setup-profile", m);
  comments.push_back({"solver", o.solver + ", aggregation " + o.aggregation});
  comments.push_back({"matrix_passed", o.hand_over ? "handed over (moved, as pamg-solve does)"
                                                   : "as a view (the solver copies it)"});
  comments.push_back({"spmv", "best of 10 fine-level double SpMVs, same process, same round"});
  comments.push_back({"cpu", "cpu_s: process CPU time (all threads) of the phase; "
                             "cpu_spmv_equivalents: cpu_s / the SpMV's best CPU time"});
  CsvWriter csv(o.csv, comments,
                {"problem", "rows", "nnz", "threads", "round", "phase", "level", "seconds",
                 "spmv_s", "spmv_equivalents", "setup_s", "setup_spmv_eq", "page_faults",
                 "iterations", "load1", "cpu_s", "spmv_cpu_s", "cpu_spmv_equivalents"});
  std::vector<int> threads;
  for (const std::string& t : split_list(o.threads)) threads.push_back(std::stoi(t));
  std::vector<std::string> names = split_list(o.problems);
  if (!o.matrix.empty())
    names.insert(names.begin(), o.matrix_name.empty()
                                    ? std::filesystem::path(o.matrix).stem().string()
                                    : o.matrix_name);
  int status = 0;
  for (std::size_t pi = 0; pi < names.size(); ++pi) {
    const bool from_file = !o.matrix.empty() && pi == 0;
    const CsrMatrix a = from_file ? read_matrix(o.matrix) : make_problem(names[pi], o.n).a;
    std::map<int, Run> best;
    for (int round = 0; round < o.repeats; ++round)
      for (int t : threads) {
        omp_set_num_threads(t);
        Run run;
        std::tie(run.spmv, run.spmv_cpu) = best_spmv(a.view(), 10);
        Params params;
        params.krylov.method = parse_krylov(o.solver);
        params.hierarchy.aggregation.kind = parse_aggregation(o.aggregation);
        CsrMatrix handed;
        if (o.hand_over) handed = a;  // outside the clock, as pamg-solve's read
        const double cpu0 = cpu_now();
        Solver s = o.hand_over ? Solver(std::move(handed), params) : Solver(a.view(), params);
        run.setup_cpu = cpu_now() - cpu0;
        run.setup = s.setup_seconds();
        run.phases = s.hierarchy_info().setup_profile;
        run.memory = s.hierarchy_info().memory_bytes;
        if (o.solve && round == 0) {
          std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);
          const SolveReport rep = s.solve(b, x);
          run.iterations = rep.iterations;
          run.residual = rep.relative_residual;
          if (!rep.converged) status = 1;
          best[t].iterations = run.iterations;
          best[t].residual = run.residual;
        }
        const std::string load = load1();
        long long faults = 0;
        for (const SetupPhase& ph : run.phases) faults += ph.page_faults;
        run.faults = faults;
        auto row = [&](const std::string& phase, int level, double sec, long long pf, double cpu) {
          csv.row({names[pi], std::to_string(a.rows), std::to_string(a.nnz()), std::to_string(t),
                   std::to_string(round), phase, std::to_string(level), fmt::format("{:.6g}", sec),
                   fmt::format("{:.6g}", run.spmv), fmt::format("{:.4g}", sec / run.spmv),
                   fmt::format("{:.6g}", run.setup), fmt::format("{:.4g}", run.setup / run.spmv),
                   std::to_string(pf), std::to_string(run.iterations), load,
                   fmt::format("{:.6g}", cpu), fmt::format("{:.6g}", run.spmv_cpu),
                   fmt::format("{:.4g}", cpu / run.spmv_cpu)});
        };
        for (const SetupPhase& ph : run.phases)
          row(ph.name, ph.level, ph.seconds, ph.page_faults, ph.cpu_seconds);
        row("setup", -1, run.setup, faults, run.setup_cpu);
        fmt::print("{} t={} round {}: setup {:.4f} s, SpMV {:.5f} s, {:.1f} SpMV-eq; CPU {:.4f} "
                   "s, SpMV {:.5f} s, {:.1f} SpMV-eq; {} page faults (load {})\n",
                   names[pi], t, round, run.setup, run.spmv, run.setup / run.spmv, run.setup_cpu,
                   run.spmv_cpu, run.setup_cpu / run.spmv_cpu, faults, load);
        Run& keep = best[t];
        if (run.setup < keep.setup) {
          const int it = keep.iterations;
          const double res = keep.residual;
          keep = run;
          keep.iterations = it;
          keep.residual = res;
        }
      }
    // The best round per thread count, phases summed over the passes of a level.
    fmt::print("\n{} ({} rows, {} nonzeros): best of {} rounds, SpMV-equivalents\n", names[pi],
               a.rows, a.nnz(), o.repeats);
    fmt::print("{:<16}{:>6}", "phase", "level");
    for (int t : threads) fmt::print("{:>12}", fmt::format("t={}", t));
    for (int t : threads) fmt::print("{:>10}", fmt::format("cpu t={}", t));
    for (int t : threads) fmt::print("{:>11}", fmt::format("faults t={}", t));
    fmt::print("\n");
    std::map<std::pair<int, std::string>, std::map<int, double>> table, cpu_table, faults;
    std::vector<std::pair<int, std::string>> order;
    for (int t : threads)
      for (const SetupPhase& ph : best[t].phases) {
        const auto key = std::make_pair(ph.level, ph.name);
        if (!table.count(key)) order.push_back(key);
        table[key][t] += ph.seconds / best[t].spmv;
        cpu_table[key][t] += ph.cpu_seconds / best[t].spmv_cpu;
        faults[key][t] += static_cast<double>(ph.page_faults);
      }
    for (const auto& key : order) {
      fmt::print("{:<16}{:>6}", key.second, key.first);
      for (int t : threads) fmt::print("{:>12.2f}", table[key][t]);
      for (int t : threads) fmt::print("{:>10.2f}", cpu_table[key][t]);
      for (int t : threads) fmt::print("{:>11.0f}", faults[key][t]);
      fmt::print("\n");
    }
    fmt::print("{:<22}", "setup (SpMV-eq)");
    for (int t : threads) fmt::print("{:>12.1f}", best[t].setup / best[t].spmv);
    fmt::print("\n{:<22}", "setup (CPU SpMV-eq)");
    for (int t : threads) fmt::print("{:>12.1f}", best[t].setup_cpu / best[t].spmv_cpu);
    fmt::print("\n{:<22}", "setup s");
    for (int t : threads) fmt::print("{:>12.4f}", best[t].setup);
    fmt::print("\n{:<22}", "setup CPU s");
    for (int t : threads) fmt::print("{:>12.4f}", best[t].setup_cpu);
    fmt::print("\n{:<22}", "SpMV s");
    for (int t : threads) fmt::print("{:>12.5f}", best[t].spmv);
    fmt::print("\n{:<22}", "SpMV CPU s");
    for (int t : threads) fmt::print("{:>12.5f}", best[t].spmv_cpu);
    fmt::print("\n{:<22}", "page faults");
    for (int t : threads) fmt::print("{:>12}", best[t].faults);
    fmt::print("\n{:<22}", "memory_bytes MB");
    for (int t : threads) fmt::print("{:>12.1f}", static_cast<double>(best[t].memory) * 1e-6);
    fmt::print("\n{:<22}", "iterations");
    for (int t : threads) fmt::print("{:>12}", best[t].iterations);
    fmt::print("\n");
    if (threads.size() > 1)
      fmt::print("setup speed-up t={} -> t={}: {:.2f}x\n", threads.front(), threads.back(),
                 best[threads.front()].setup / best[threads.back()].setup);
  }
  fmt::print("wrote {}\n", o.csv);
  return status;
}

}  // namespace

void add_setup_profile(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SetupProfileOptions>();
  CLI::App* sub = app.add_subcommand(
      "setup-profile", "the PA-AMG setup per phase and level in fine-level SpMV-equivalents");
  sub->add_option("--matrix", o->matrix, "a matrix file, measured before the --problems");
  sub->add_option("--matrix-name", o->matrix_name, "the file's name in the CSV (default: stem)");
  sub->add_option("--problems", o->problems, "comma list: poisson2d, poisson3d ('' for none)")
      ->capture_default_str();
  sub->add_option("--n", o->n, "rows of the generated problems")->capture_default_str();
  sub->add_option("--threads", o->threads, "comma list of thread counts, alternated per round")
      ->capture_default_str();
  sub->add_option("--repeats", o->repeats, "rounds; the fastest setup per thread count is kept")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--solver", o->solver, "Krylov method (its setup: auto takes quality pairing)")
      ->capture_default_str();
  sub->add_option("--aggregation", o->aggregation, "pairwise, quality or auto")
      ->capture_default_str();
  sub->add_flag("!--no-solve", o->solve, "skip the one solve per thread count (iterations)");
  sub->add_flag("--hand-over", o->hand_over,
                "move the matrix into the solver as pamg-solve does (a copy made before the clock)");
  sub->add_option("--csv", o->csv, "output CSV")->required();
  sub->add_option("--commit", o->commit, "commit for the CSV header (default: configure time)");
  sub->callback([o, &exit_code] { exit_code = run_setup_profile(*o); });
}

}  // namespace pamg::bench
