// pamg-bench cycle-cost: what one K-cycle costs against the machine's memory bandwidth.
// On each matrix: a stream-like bandwidth (copy and triad over arrays far beyond the caches, at
// the OpenMP threads set), the fine-level SpMV in double, one preconditioner application (one
// K-cycle from level 0) and one BiCGSTAB iteration, each with a model of the bytes it moves
// (matrices at their stored precision times the passes the cycle made over each level, counted
// by the cycle itself, plus vector traffic: KCycle::counts), hence the achieved bandwidth as a
// fraction of the stream triad and the SpMV-equivalents per application, by time and by bytes.
// The fused cycle and the unfused one (KCycle::set_fused(false), the cycle before the fusions)
// run on the same hierarchy in the same run, alternating, so their ratio is not the machine's
// load. One CSV row per problem and path, and one per problem, path and level (--levels-csv).
//   OMP_NUM_THREADS=1 pamg-bench cycle-cost --problems mps2d-jitter,poisson2d,poisson3d
//       --n 1000000 --csv bench/results/cycle_cost_t1.csv
// --auto measures the cycle of --precond auto --solver auto instead of the plain defaults.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <omp.h>
#include <random>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "pamg/error.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/io.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/krylov.hpp"
#include "pamg/params.hpp"
#include "pamg/vector_ops.hpp"
#include "scaling_problems.hpp"
#include "subcommands.hpp"

namespace pamg::bench {
namespace {

struct CycleCostOptions {
  std::string problems = "mps2d-jitter,poisson2d,poisson3d";
  std::string matrix;       // a matrix file, measured before the generated problems
  std::string matrix_name;  // its name in the CSV (default: the file's stem)
  long long n = 1000000;
  int repeats = 5;
  int solve_repeats = 3;
  double stream_mb = 256;  // per array
  std::string csv, levels_csv, commit;
  // The cycle pamg::Solver builds for --precond auto --solver auto on a symmetric matrix
  // (solver.cpp: quality pairing, the line smoother), in place of the plain defaults. The solve
  // stays BiCGSTAB, as the iteration's byte model below is BiCGSTAB's.
  bool auto_settings = false;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
// CPU seconds of the process (all its threads): on a loaded machine a descheduled run loses
// wall time but not CPU time, so at 1 thread the CPU-time ratios are the steadier ones.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "nan"; }
std::string load1() {
  std::ifstream in("/proc/loadavg");
  std::string l;
  in >> l;
  return l;
}

struct Stream {
  double copy = 0, triad = 0;  // bytes per second: 16 per element for copy, 24 for triad
  double triad_cpu = 0;        // bytes per CPU second of all threads, times the threads
};
// STREAM's copy and triad (McCalpin), best of `repeats`, counting no write-allocate traffic as
// the cycle's model does not.
Stream measure_stream(double mb, int repeats) {
  const std::size_t n = static_cast<std::size_t>(mb * 1024 * 1024 / sizeof(double));
  std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
  const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < sn; ++i) a[i] = 1.0, b[i] = 2.0, c[i] = 0.5;
  double tc = INFINITY, tt = INFINITY, ttc = INFINITY;
  for (int r = 0; r < repeats; ++r) {
    auto t = Clock::now();
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) c[i] = b[i];
    tc = std::min(tc, since(t));
    t = Clock::now();
    const double c0 = cpu_now();
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < sn; ++i) a[i] = b[i] + 3.0 * c[i];
    tt = std::min(tt, since(t));
    ttc = std::min(ttc, cpu_now() - c0);
  }
  if (a[n / 2] != 2.0 + 3.0 * 2.0) throw Error("cycle-cost: the stream triad computed a wrong value");
  return {16.0 * static_cast<double>(n) / tc, 24.0 * static_cast<double>(n) / tt,
          24.0 * static_cast<double>(n) / ttc * omp_get_max_threads()};
}

CsrMatrix make_matrix(const std::string& name, long long n) {
  if (name == "mps2d-jitter")  // the seed's: jitter 0.3, re = 2.1 l0 (as pamg-bench suite)
    return std::move(make_scaling_problem(scaling_variant("base", 2.1, 0.3), n, 1).a);
  if (name == "poisson2d" || name == "poisson3d") return std::move(make_problem(name, n).a);
  throw Error("cycle-cost: unknown problem '" + name +
              "'; known: mps2d-jitter, poisson2d, poisson3d (or --matrix FILE)");
}

double matrix_bytes(const Level& l) {
  const double vb = l.val32.empty() ? sizeof(double) : sizeof(float);
  return static_cast<double>(l.a.nnz()) * (vb + sizeof(index_t)) +
         static_cast<double>(l.a.rows + 1) * sizeof(offset_t);
}

// Bytes of the levels' passes and vectors recorded in the cycle's counts, per level.
std::vector<double> level_bytes(const Hierarchy& h, const KCycle& kc) {
  std::vector<double> out;
  for (int k = 0; k < h.num_levels(); ++k) {
    const KCycle::LevelCount& c = kc.counts()[k];
    out.push_back(static_cast<double>(c.matrix_passes) * matrix_bytes(h.level(k)) +
                  static_cast<double>(c.restricted_passes) * kc.restricted_bytes(k) +
                  static_cast<double>(c.first_sweep_passes) * kc.first_sweep_bytes(k) +
                  c.vector_bytes);
  }
  return out;
}

struct PathResult {
  double cycle_cpu = INFINITY, solve_cpu = INFINITY;
  double cycle_s = INFINITY, cycle_bytes = 0, iteration_s = 0, iteration_bytes = 0, solve_s = 0;
  int iterations = 0;
  double residual = 0;
  std::vector<KCycle::LevelCount> counts;  // of one application
  // Of the whole solve: a solve's residuals, unlike the one application above, can take the
  // K-cycle's second inner step at every level (the seed: level k visited 2^k times, session 15).
  std::vector<KCycle::LevelCount> solve_counts;
  std::vector<double> bytes;               // per level, of one application
};

// A level's count in a solve per application of the cycle (the finest level's visits).
double per_application(const std::vector<KCycle::LevelCount>& c, int k,
                       long long KCycle::LevelCount::*field) {
  if (c.empty() || c[0].visits == 0) return 0;
  return static_cast<double>(c[k].*field) / static_cast<double>(c[0].visits);
}

int run_cycle_cost(const CycleCostOptions& o) {
  const Machine m = describe_machine(o.commit);
  const int threads = omp_get_max_threads();
  fmt::print("cycle-cost: {} threads, stream arrays of {} MB\n", threads, o.stream_mb);
  const Stream st = measure_stream(o.stream_mb, o.repeats);
  fmt::print("stream: copy {:.2f} GB/s, triad {:.2f} GB/s\n", st.copy * 1e-9, st.triad * 1e-9);
  CsvComments comments = machine_comments("pamg-bench cycle-cost", m);
  comments.push_back({"settings", o.auto_settings ? "auto's cycle (--auto: quality pairing, line "
                                                    "smoother on a symmetric matrix)"
                                                  : "plain defaults"});
  comments.push_back({"model", "bytes = matrix passes x (nnz (value + 4) + 8 (rows + 1)) + "
                               "restricted passes x P^T U bytes + first-sweep passes x (entries "
                               "in the ranges (value + 4) + 16 rows) + vectors (8 per double read or "
                               "written, 4 per index; no write-allocate; coarsest solve excluded)"});
  CsvWriter csv(o.csv, comments,
                {"problem", "rows", "nnz", "levels", "threads", "path", "stream_copy_GBs",
                 "stream_triad_GBs", "spmv_s", "spmv_bytes", "spmv_frac_triad", "cycle_s",
                 "cycle_bytes", "cycle_frac_triad", "spmv_eq_time", "spmv_eq_bytes",
                 "fine_matrix_passes", "fine_restricted_passes", "iterations",
                 "relative_residual", "iteration_s", "iteration_bytes", "iteration_frac_triad",
                 "iteration_spmv_eq_time", "solve_s", "cycle_speedup_vs_unfused",
                 "iteration_speedup_vs_unfused", "cycle_build_s", "cycle_build_s_unfused",
                 "restricted_MB", "stream_triad_cpu_GBs", "spmv_cpu_s", "cycle_cpu_s",
                 "spmv_eq_cpu", "iteration_cpu_s", "iteration_spmv_eq_cpu",
                 "cycle_cpu_speedup_vs_unfused", "iteration_cpu_speedup_vs_unfused", "load1"});
  std::unique_ptr<CsvWriter> lcsv;
  if (!o.levels_csv.empty())
    lcsv = std::make_unique<CsvWriter>(
        o.levels_csv, comments,
        std::vector<std::string>{"problem", "path", "level", "rows", "nnz", "value_bytes",
                                 "matrix_bytes", "restricted_bytes", "visits", "matrix_passes",
                                 "restricted_passes", "vector_bytes", "bytes_per_cycle",
                                 "first_sweep_bytes", "first_sweep_passes",
                                 "solve_visits_per_application",
                                 "solve_matrix_passes_per_application"});
  std::vector<std::string> names = split_list(o.problems);
  const std::string file_name = o.matrix_name.empty()
                                    ? std::filesystem::path(o.matrix).stem().string()
                                    : o.matrix_name;
  if (!o.matrix.empty()) names.insert(names.begin(), file_name);
  for (std::size_t pi = 0; pi < names.size(); ++pi) {
    const std::string& name = names[pi];
    const bool from_file = !o.matrix.empty() && pi == 0;
    const CsrMatrix a = from_file ? read_matrix(o.matrix) : make_matrix(name, o.n);
    Params params;
    if (o.auto_settings && is_symmetric(a.view())) {
      params.hierarchy.aggregation.kind = AggregationKind::quality;
      params.hierarchy.symmetry = Symmetry::symmetric;
      params.cycle.line_smoother = true;
    }
    Hierarchy h(a.view(), params.hierarchy);
    // The cycle's own construction: the smoother's colouring and the restricted upper parts;
    // with two pre-smoothing sweeps it builds no restricted parts (the colouring alone).
    auto t0 = Clock::now();
    KCycle kc(h, params.cycle);
    const double build_s = since(t0);
    CycleParams two_sweeps = params.cycle;
    two_sweeps.pre_smooth = 2;
    t0 = Clock::now();
    { KCycle plain(h, two_sweeps); }
    const double build_plain_s = since(t0);
    double restricted = 0;
    for (int k = 0; k < h.num_levels(); ++k) restricted += kc.restricted_bytes(k);
    const std::size_t n = a.rows;
    std::vector<double> x(n), y(n), z(n);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (double& v : x) v = u(rng);
    // The fine-level SpMV in double: the unit of the SpMV-equivalents.
    double spmv_s = INFINITY, spmv_cpu = INFINITY;
    for (int r = 0; r < 2 * o.repeats; ++r) {
      t0 = Clock::now();
      const double c0 = cpu_now();
      spmv(a.view(), x, y);
      spmv_s = std::min(spmv_s, since(t0));
      spmv_cpu = std::min(spmv_cpu, cpu_now() - c0);
    }
    const double spmv_bytes = static_cast<double>(a.nnz()) * (sizeof(double) + sizeof(index_t)) +
                              static_cast<double>(n + 1) * sizeof(offset_t) + 16.0 * n;
    // One application per path, alternating, on the residual of a random x. Paths: 0 unfused,
    // 1 fused, 2 fused with the first sweep over whole rows (the fused cycle of session 9,
    // before the first-sweep ranges).
    constexpr int kPaths = 3;
    const char* path_names[kPaths] = {"unfused", "fused", "fused-full-first-sweep"};
    auto set_path = [&](int p) {
      kc.set_fused(p != 0);
      kc.set_first_sweep_ranges(p != 2);
    };
    PathResult res[kPaths];
    for (int r = 0; r < o.repeats; ++r)
      for (int p = 0; p < kPaths; ++p) {
        set_path(p);
        kc.reset_counts();
        t0 = Clock::now();
        const double c0 = cpu_now();
        kc.apply(y, z);
        res[p].cycle_s = std::min(res[p].cycle_s, since(t0));
        res[p].cycle_cpu = std::min(res[p].cycle_cpu, cpu_now() - c0);
        res[p].counts = kc.counts();
        res[p].bytes = level_bytes(h, kc);
      }
    // BiCGSTAB to 1e-8 from x = 0 with b = 1, the cycle's traffic in the solve averaged per
    // application. The iteration's own vector work: 144 bytes per row (its 18 vector streams
    // beside the two products; krylov.cpp fuses two inner products into them, on both paths).
    for (int r = 0; r < o.solve_repeats; ++r)
      for (int p = 0; p < kPaths; ++p) {
        set_path(p);
        kc.reset_counts();
        std::vector<double> b(n, 1.0), xs(n, 0.0);
        SolveReport rep;
        const double c0 = cpu_now();
        krylov_solve(a.view(), kc, b, xs, params.krylov, rep);
        PathResult& q = res[p];
        q.solve_cpu = std::min(q.solve_cpu, cpu_now() - c0);
        if (r == 0 || rep.solve_seconds < q.solve_s) q.solve_s = rep.solve_seconds;
        q.iterations = rep.iterations;
        q.residual = rep.relative_residual;
        const std::vector<double> lb = level_bytes(h, kc);
        double all = 0;
        for (double v : lb) all += v;
        const double applications = static_cast<double>(kc.counts()[0].visits);
        q.solve_counts = kc.counts();
        q.iteration_bytes = 2.0 * all / std::max(applications, 1.0) + 2.0 * spmv_bytes + 144.0 * n;
      }
    for (int p = 0; p < kPaths; ++p) {
      PathResult& q = res[p];
      q.iteration_s = q.solve_s / std::max(q.iterations, 1);
      q.cycle_bytes = 0;
      for (double v : q.bytes) q.cycle_bytes += v;
    }
    for (int p = 0; p < kPaths; ++p) {
      const PathResult& q = res[p];
      const std::string path = path_names[p];
      csv.row({name, std::to_string(a.rows), std::to_string(a.nnz()),
               std::to_string(h.num_levels()), std::to_string(threads), path,
               num(st.copy * 1e-9), num(st.triad * 1e-9), num(spmv_s), num(spmv_bytes),
               num(spmv_bytes / spmv_s / st.triad), num(q.cycle_s), num(q.cycle_bytes),
               num(q.cycle_bytes / q.cycle_s / st.triad), num(q.cycle_s / spmv_s),
               num(q.cycle_bytes / spmv_bytes), std::to_string(q.counts[0].matrix_passes),
               std::to_string(q.counts[0].restricted_passes), std::to_string(q.iterations),
               num(q.residual), num(q.iteration_s), num(q.iteration_bytes),
               num(q.iteration_bytes / q.iteration_s / st.triad), num(q.iteration_s / spmv_s),
               num(q.solve_s), num(res[0].cycle_s / q.cycle_s),
               num(res[0].iteration_s / q.iteration_s), num(p != 0 ? build_s : build_plain_s),
               num(build_plain_s), num(restricted * 1e-6), num(st.triad_cpu * 1e-9),
               num(spmv_cpu), num(q.cycle_cpu), num(q.cycle_cpu / spmv_cpu),
               num(q.solve_cpu / std::max(q.iterations, 1)),
               num(q.solve_cpu / std::max(q.iterations, 1) / spmv_cpu),
               num(res[0].cycle_cpu / q.cycle_cpu), num(res[0].solve_cpu / q.solve_cpu), load1()});
      fmt::print("{:>14} {:>8}: cycle {:.4f} s = {:.1f} SpMV (model {:.1f}), {:.0f} % of triad;"
                 " iteration {:.4f} s = {:.1f} SpMV, {} it, res {:.2e}\n",
                 name, path, q.cycle_s, q.cycle_s / spmv_s, q.cycle_bytes / spmv_bytes,
                 100 * q.cycle_bytes / q.cycle_s / st.triad, q.iteration_s,
                 q.iteration_s / spmv_s, q.iterations, q.residual);
      if (lcsv)
        for (int k = 0; k < h.num_levels(); ++k) {
          const Level& l = h.level(k);
          const KCycle::LevelCount& c = q.counts[k];
          lcsv->row({name, path, std::to_string(k), std::to_string(l.a.rows),
                     std::to_string(l.a.nnz()), l.val32.empty() ? "8" : "4",
                     num(matrix_bytes(l)), num(kc.restricted_bytes(k)), std::to_string(c.visits),
                     std::to_string(c.matrix_passes), std::to_string(c.restricted_passes),
                     num(c.vector_bytes), num(q.bytes[k]), num(kc.first_sweep_bytes(k)),
                     std::to_string(c.first_sweep_passes),
                     num(per_application(q.solve_counts, k, &KCycle::LevelCount::visits)),
                     num(per_application(q.solve_counts, k, &KCycle::LevelCount::matrix_passes))});
        }
    }
    fmt::print("{:>14}: SpMV {:.4f} s ({:.0f} % of triad), fused/unfused cycle {:.3f} (cpu {:.3f}), "
               "iteration {:.3f} (cpu {:.3f}); fused/full-first-sweep cycle cpu {:.3f}, "
               "iteration cpu {:.3f}; cycle build {:.1f} SpMV ({:.1f} without P^T U), "
               "P^T U {:.1f} MB\n",
               name, spmv_s, 100 * spmv_bytes / spmv_s / st.triad,
               res[1].cycle_s / res[0].cycle_s, res[1].cycle_cpu / res[0].cycle_cpu,
               res[1].iteration_s / res[0].iteration_s, res[1].solve_cpu / res[0].solve_cpu,
               res[1].cycle_cpu / res[2].cycle_cpu, res[1].solve_cpu / res[2].solve_cpu,
               build_s / spmv_s, build_plain_s / spmv_s, restricted * 1e-6);
    std::fflush(stdout);
  }
  fmt::print("wrote {}\n", o.csv);
  return 0;
}

}  // namespace

void add_cycle_cost(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CycleCostOptions>();
  CLI::App* sub = app.add_subcommand(
      "cycle-cost", "bytes and time of one K-cycle against a stream bandwidth and the SpMV");
  sub->add_option("--problems", o->problems, "comma list: mps2d-jitter, poisson2d, poisson3d")
      ->capture_default_str();
  sub->add_option("--matrix", o->matrix,
                  "a matrix file (Matrix Market or PETSc), measured before the --problems "
                  "(--problems '' for the file alone)");
  sub->add_option("--matrix-name", o->matrix_name, "the file's name in the CSV (default: stem)");
  sub->add_option("--n", o->n, "rows of the generated problems")->capture_default_str();
  sub->add_option("--repeats", o->repeats, "timed runs of each measurement; the fastest is kept")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--solve-repeats", o->solve_repeats,
                  "BiCGSTAB solves per path (alternating); the fastest gives the iteration time")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--stream-mb", o->stream_mb, "MB per stream array (far beyond the caches)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--csv", o->csv, "output CSV")->required();
  sub->add_option("--levels-csv", o->levels_csv, "per-level passes and bytes CSV");
  sub->add_flag("--auto", o->auto_settings,
               "--precond auto --solver auto's cycle for a symmetric matrix (quality pairing, "
               "line smoother; the solve stays BiCGSTAB) instead of the plain defaults");
  sub->add_option("--commit", o->commit, "commit for the CSV header (default: configure time)");
  sub->callback([o, &exit_code] { exit_code = run_cycle_cost(*o); });
}

}  // namespace pamg::bench
