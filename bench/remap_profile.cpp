// pamg-bench remap-profile: the reuse path's setup (Solver::remap, issue 12 item 4) per phase
// and level, repeated many times in one process on one matrix, so that its phases can be
// compared between two builds to about 0.2 ms on a loaded machine, where whole dam break runs
// differ by ±0.6 ms of reused setup a step from process to process
// (docs/history/solver-log.md, "Session 14: the dam break's reuse step, profiled (dam14)").
// The parameters are the dam break's (PA-AMG, the library's cycle defaults, symmetric by
// construction, the coarse factorisation kept) and the map is the identity: every remap is the
// common dam-break step in which the rows and the coarse patterns hold. A solve before and after
// the remaps must take the same iterations (the values are recomputed bitwise the same); else
// the exit status is 1.
//   OMP_NUM_THREADS=1 pamg-bench remap-profile --matrix dam_like.petsc --repeats 150
//       --csv bench/results/dam14_s14/remap_profile.csv
// --hand-over: each remap takes a fresh copy of the matrix over (Solver::remap(CsrMatrix&&), the
// dam break's path since session 15: no copy, and the checks inside level 0's values pass).
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "bench_common.hpp"
#include "pamg/gallery.hpp"
#include "pamg/io.hpp"
#include "pamg/solver.hpp"
#include "subcommands.hpp"

namespace pamg::bench {
namespace {

struct RemapProfileOptions {
  std::string matrix, csv, commit;
  int grid = 150;  // without --matrix: the 5-point Poisson matrix on grid x grid points
  int repeats = 100;
  int threads = 1;
  bool hand_over = false;  // each remap takes a copy of the matrix over (as the dam break)
};

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

int solve_iterations(Solver& s, index_t rows) {
  std::vector<double> b(static_cast<std::size_t>(rows), 1.0), x(static_cast<std::size_t>(rows));
  return s.solve(b, x).iterations;
}

// Minimum and median of v (not empty), in ms.
std::pair<double, double> min_median_ms(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v.front() * 1e3, v[v.size() / 2] * 1e3};
}

int run_remap_profile(const RemapProfileOptions& o) {
  omp_set_num_threads(o.threads);
  const CsrMatrix a = o.matrix.empty() ? gallery::poisson2d(o.grid, o.grid) : read_matrix(o.matrix);
  Params p;
  p.preconditioner = PrecondKind::pa_amg;
  p.reuse.enabled = true;
  p.reuse.keep_coarse_factor = true;           // as the dam break (Simulation::backend_params)
  p.hierarchy.symmetry = Symmetry::symmetric;  // as the dam break: no symmetry test
  Solver s(a.view(), p);
  const int before = solve_iterations(s, a.rows);
  std::vector<index_t> same(static_cast<std::size_t>(a.rows));
  std::iota(same.begin(), same.end(), index_t{0});
  // Per phase and level (in the profile's first order), the CPU and wall seconds of each remap.
  std::vector<std::pair<std::string, int>> order;
  std::map<std::pair<std::string, int>, std::pair<std::vector<double>, std::vector<double>>> t;
  std::vector<double> total_cpu, total_wall;
  for (int r = 0; r < o.repeats; ++r) {
    CsrMatrix next = o.hand_over ? copy(a.view()) : CsrMatrix{};  // untimed, as the assembly
    const double c0 = cpu_now();
    const auto w0 = std::chrono::steady_clock::now();
    if (!(o.hand_over ? s.remap(std::move(next), same) : s.remap(a.view(), same))) {
      fmt::print(stderr, "remap-profile: remap {} fell back to a full setup\n", r);
      return 1;
    }
    total_wall.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
    total_cpu.push_back(cpu_now() - c0);
    for (const SetupPhase& ph : s.hierarchy_info().setup_profile) {
      const auto key = std::make_pair(ph.name, ph.level);
      if (!t.count(key)) order.push_back(key);
      t[key].first.push_back(ph.cpu_seconds);
      t[key].second.push_back(ph.seconds);
    }
  }
  const int after = solve_iterations(s, a.rows);
  const Machine m = describe_machine(o.commit);
  CsvComments comments = machine_comments("pamg-bench remap-profile", m);
  comments.push_back(
      {"matrix", o.matrix.empty() ? fmt::format("poisson2d {0} x {0}", o.grid) : o.matrix});
  comments.push_back({"size", fmt::format("{} rows, {} entries, {} levels", a.rows, a.nnz(),
                                          s.hierarchy_info().levels.size())});
  comments.push_back({"remap", o.hand_over ? "Solver::remap(CsrMatrix&&) of a fresh copy, the "
                                              "identity map, dam break parameters"
                                            : "Solver::remap with the identity map, dam break "
                                              "parameters"});
  comments.push_back(
      {"iterations", fmt::format("{} after the setup, {} after the remaps", before, after)});
  CsvWriter csv(o.csv, comments,
                {"phase", "level", "repeats", "min_cpu_ms", "median_cpu_ms", "min_wall_ms",
                 "median_wall_ms"});
  fmt::print("{:<18}{:>6}{:>12}{:>12}\n", "phase", "level", "min CPU ms", "median");
  auto row = [&](const std::string& name, int level, const std::vector<double>& cpu,
                 const std::vector<double>& wall) {
    const auto [cmin, cmed] = min_median_ms(cpu);
    const auto [wmin, wmed] = min_median_ms(wall);
    csv.row({name, std::to_string(level), std::to_string(cpu.size()), fmt::format("{:.4f}", cmin),
             fmt::format("{:.4f}", cmed), fmt::format("{:.4f}", wmin),
             fmt::format("{:.4f}", wmed)});
    fmt::print("{:<18}{:>6}{:>12.3f}{:>12.3f}\n", name, level, cmin, cmed);
  };
  for (const auto& key : order) row(key.first, key.second, t[key].first, t[key].second);
  row("total", -1, total_cpu, total_wall);
  fmt::print("iterations: {} after the setup, {} after {} remaps\nwrote {}\n", before, after,
             o.repeats, o.csv);
  return before == after ? 0 : 1;
}

}  // namespace

void add_remap_profile(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RemapProfileOptions>();
  CLI::App* sub = app.add_subcommand(
      "remap-profile", "the reuse path's setup (Solver::remap) per phase and level, repeated");
  sub->add_option("--matrix", o->matrix, "a matrix file (default: the 5-point Poisson grid)");
  sub->add_option("--grid", o->grid, "points per side of the default grid")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  sub->add_option("--repeats", o->repeats, "remaps; the minimum and median are written")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--threads", o->threads, "OpenMP threads")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_flag("--hand-over", o->hand_over,
                "each remap takes a fresh copy of the matrix over (Solver::remap(CsrMatrix&&))");
  sub->add_option("--csv", o->csv, "output CSV")->required();
  sub->add_option("--commit", o->commit, "commit for the CSV header (default: configure time)");
  sub->callback([o, &exit_code] { exit_code = run_remap_profile(*o); });
}

}  // namespace pamg::bench
