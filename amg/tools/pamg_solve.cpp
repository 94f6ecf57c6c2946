// pamg-solve: solves A x = b for a Matrix Market or PETSc binary matrix (the format read from
// the file's content) with any backend, and reports the work. Before reading, the expected peak
// memory (from the file's header) is compared with the machine's available memory and a run
// that would not fit is refused; --dry-run prints that estimate and stops.
// Exit status: 0 converged (or dry run that fits), 1 not converged, 2 bad input or options, or
// refused for memory (one line on stderr).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pamg/backend.hpp"
#include "pamg/coarse_numbering.hpp"
#include "pamg/csr.hpp"
#include "pamg/error.hpp"
#include "pamg/io.hpp"
#include "pamg/memory.hpp"
#include "pamg/params.hpp"
#include "pamg/report.hpp"
#include "pamg/vector_ops.hpp"

namespace {

constexpr int exit_converged = 0;
constexpr int exit_not_converged = 1;
constexpr int exit_bad_input = 2;

struct Options {
  std::string matrix;
  std::string rhs;
  std::string output;
  double tol = pamg::KrylovParams{}.tolerance;
  int max_iter = pamg::KrylovParams{}.max_iterations;
  // The library's defaults (`auto` since session 11; bicgstab and pa-amg before).
  std::string solver{pamg::to_string(pamg::KrylovParams{}.method)};
  std::string precond{pamg::to_string(pamg::Params{}.preconditioner)};
  int threads = 0;  // 0: OpenMP's default
  int coarse_size = pamg::HierarchyParams{}.coarse_size;
  long long coarse_nonzeros = pamg::HierarchyParams{}.coarse_nonzeros;
  double strength = pamg::AggregationParams{}.strength;
  int pairing_block_rows = pamg::AggregationParams{}.block_rows;
  std::string aggregation{pamg::to_string(pamg::AggregationParams{}.kind)};
  std::string coarse_numbering{pamg::to_string(pamg::HierarchyParams{}.coarse_numbering)};
  std::string symmetry{pamg::to_string(pamg::HierarchyParams{}.symmetry)};
  double quality_bound = pamg::AggregationParams{}.quality_bound;
  std::string quality_check = "pair-matrix";
  std::string cycle_precision = "single";
  std::string cycle_coefficients = "adaptive";
  bool json = false;
  bool dry_run = false;
  bool skip_memory_check = false;
  int verbosity = 0;
};

// Input problems found here rather than in the library: main() prints them as one line.
[[noreturn]] void fail(const std::string& what) { throw pamg::Error(what); }

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : "|") + n;
  return s;
}

double gb(std::uint64_t bytes) { return static_cast<double>(bytes) / 1e9; }

// The estimate of this run against the memory the machine has free; throws when it does not
// fit (unless told to go ahead), prints it with --dry-run.
void check_memory(const Options& o, const pamg::MatrixFileInfo& info) {
  const pamg::MemoryEstimate e =
      pamg::estimate_solve_memory(info, o.precond, omp_get_max_threads(), true);
  const std::uint64_t available = pamg::available_memory_bytes();
  const std::uint64_t total = pamg::total_memory_bytes();
  if (o.dry_run) {
    std::printf("matrix     %s: %s, %d rows, %lld nonzeros (%lld stored), %.3f GB file\n",
                o.matrix.c_str(), info.format == pamg::FileFormat::petsc_binary ? "PETSc binary" : "Matrix Market",
                info.rows, static_cast<long long>(info.nonzeros),
                static_cast<long long>(info.stored_entries), gb(info.file_bytes));
    if (e.known) {
      std::printf("memory     CSR %.3f GB; read %.3f GB, setup %.3f GB, solve %.3f GB: peak %.3f GB\n",
                  gb(e.matrix_bytes), gb(e.read_bytes), gb(e.setup_bytes), gb(e.solve_bytes),
                  gb(e.peak_bytes));
    } else {
      std::printf("memory     CSR %.3f GB, read %.3f GB; %s\n", gb(e.matrix_bytes), gb(e.read_bytes), e.basis.c_str());
    }
    std::printf("basis      %s\n", e.basis.c_str());
    std::printf("machine    %.3f GB total, %.3f GB available\n", gb(total), gb(available));
  }
  const std::uint64_t need = e.known ? e.peak_bytes : e.read_bytes;
  if (available > 0 && need > available && !o.skip_memory_check)
    fail(o.matrix + ": refused: the run needs about " + std::to_string(gb(need)).substr(0, 6) +
         " GB at its peak (" + e.basis + "), the machine has " +
         std::to_string(gb(available)).substr(0, 6) + " GB available of " +
         std::to_string(gb(total)).substr(0, 6) + " GB (--skip-memory-check runs anyway)");
  if (o.dry_run) std::printf("verdict    fits\n");
}

int run(const Options& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);

  const pamg::MatrixFileInfo info = pamg::peek_matrix_file(o.matrix);
  check_memory(o, info);
  if (o.dry_run) return exit_converged;

  const auto read_start = std::chrono::steady_clock::now();
  pamg::CsrMatrix a = pamg::read_matrix(o.matrix);
  const double read_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - read_start).count();
  const pamg::index_t rows = a.rows;
  const pamg::offset_t nnz = a.nnz();
  std::vector<double> b(static_cast<std::size_t>(rows), 1.0);
  if (!o.rhs.empty()) {
    b = pamg::read_vector(o.rhs);
    if (b.size() != static_cast<std::size_t>(rows))
      fail(o.rhs + ": " + std::to_string(b.size()) + " entries, but " + o.matrix + " has " +
           std::to_string(rows) + " rows");
  }

  pamg::Params params;
  params.krylov.method = pamg::parse_krylov(o.solver);
  params.krylov.tolerance = o.tol;
  params.krylov.max_iterations = o.max_iter;
  params.hierarchy.coarse_size = o.coarse_size;
  params.hierarchy.coarse_nonzeros = o.coarse_nonzeros;
  params.hierarchy.aggregation.strength = o.strength;
  params.hierarchy.aggregation.block_rows = o.pairing_block_rows;
  params.hierarchy.aggregation.kind = pamg::parse_aggregation(o.aggregation);
  params.hierarchy.symmetry = pamg::parse_symmetry(o.symmetry);
  params.hierarchy.coarse_numbering = pamg::parse_coarse_numbering(o.coarse_numbering);
  params.hierarchy.aggregation.quality_bound = o.quality_bound;
  params.hierarchy.aggregation.exact_quality = o.quality_check == "exact";
  params.hierarchy.single_precision_cycle = o.cycle_precision == "single";
  params.cycle.fixed_coefficients = o.cycle_coefficients == "fixed";
  params.verbosity = o.verbosity;
  std::unique_ptr<pamg::Backend> backend = pamg::make_backend(o.precond, params);

  std::vector<double> x(b.size(), 0.0);
  pamg::SolveReport report;
  double solve_cpu = 0.0;  // process CPU of the solve, all threads (steadier than wall at load)
  try {
    backend->setup(std::move(a));  // the backend keeps it (or its hierarchy a copy): one less
    const double cpu0 = process_cpu_seconds();
    report = backend->solve(b, x);
    solve_cpu = process_cpu_seconds() - cpu0;
  } catch (const pamg::Error& e) {
    fail(o.matrix + ": " + e.what());  // validation messages name the row, not the file
  }
  // Recomputed by the backend from the returned x: ||b - A x|| / ||b||.
  const double rel = report.relative_residual;
  const int threads = omp_get_max_threads();
  if (!o.output.empty()) pamg::write_vector(o.output, x);
  const std::uint64_t peak = pamg::peak_resident_bytes();

  const pamg::HierarchyInfo& h = report.hierarchy;
  if (o.json) {
    const nlohmann::json j = {
        {"matrix", o.matrix},
        {"format", info.format == pamg::FileFormat::petsc_binary ? "petsc" : "matrix-market"},
        {"rows", rows},
        {"nnz", nnz},
        {"read_seconds", read_seconds},
        {"peak_rss_bytes", peak},
        {"levels", h.levels.size()},
        {"operator_complexity", h.operator_complexity},
        {"grid_complexity", h.grid_complexity},
        {"memory_bytes", h.memory_bytes},
        {"setup_seconds", report.setup_seconds},
        {"setup_cpu_seconds", report.setup_cpu_seconds},  // process CPU, all threads
        {"solve_seconds", report.solve_seconds},
        {"solve_cpu_seconds", solve_cpu},  // process CPU, all threads
        {"iterations", report.iterations},
        {"relative_residual", rel},  // NaN prints as null
        {"tolerance", o.tol},
        {"converged", report.converged},
        {"reason", std::string(pamg::to_string(report.reason))},
        {"accuracy_floor", report.accuracy_floor},
        {"solver", o.solver},
        {"precond", std::string(backend->name())},
        {"threads", threads},
    };
    std::cout << j.dump() << '\n';
  } else {
    std::printf("matrix     %s: %d rows, %lld nonzeros\n", o.matrix.c_str(), rows,
                static_cast<long long>(nnz));
    std::printf("read       %.4f s, %.1f MB/s\n", read_seconds,
                static_cast<double>(info.file_bytes) / 1e6 / std::max(read_seconds, 1e-9));
    std::printf("method     %s + %s, %d thread%s\n", o.solver.c_str(),
                std::string(backend->name()).c_str(), threads, threads == 1 ? "" : "s");
    if (!h.levels.empty())
      std::printf("hierarchy  %zu level%s, operator complexity %.3f, grid complexity %.3f\n",
                  h.levels.size(), h.levels.size() == 1 ? "" : "s", h.operator_complexity,
                  h.grid_complexity);
    std::printf("setup      %.4f s\n", report.setup_seconds);
    std::printf("solve      %.4f s, %d iterations\n", report.solve_seconds, report.iterations);
    std::printf("result     %s, relative residual %.3e (tolerance %.1e)\n",
                report.converged ? "converged" : std::string(pamg::to_string(report.reason)).c_str(),
                rel, o.tol);
    if (!report.converged && report.accuracy_floor > 0)
      std::printf("floor      relative residual attainable near x: about %.1e\n",
                  report.accuracy_floor);
    std::printf("memory     peak resident %.3f GB\n", gb(peak));
  }
  std::fflush(stdout);
  return report.converged ? exit_converged : exit_not_converged;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Solve A x = b for a Matrix Market or PETSc binary matrix A (x0 = 0, b = ones by default)",
               "pamg-solve"};
  app.add_option("matrix", o.matrix, "A: Matrix Market or PETSc binary (told apart by content)")->required();
  app.add_option("--rhs", o.rhs, "b: Matrix Market or PETSc binary vector (default: all ones)");
  app.add_option("-o,--output", o.output,
                 "write the solution x (PETSc binary for .petsc/.bin, else Matrix Market)");
  app.add_option("--tol", o.tol, "tolerance on ||b - A x|| / ||b||")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--max-iter", o.max_iter, "iteration cap")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--solver", o.solver,
                 "Krylov method (auto: FCG around PA-AMG for a symmetric matrix, BiCGSTAB with "
                 "the fixed-coefficient cycle otherwise, BiCGSTAB for the other backends)")
      ->capture_default_str()
      ->check(CLI::IsMember({"bicgstab", "cg", "fcg", "gcr", "auto"}));
  app.add_option("--precond", o.precond,
                 "backend: " + join(pamg::backend_names()) +
                     " (auto: unpreconditioned below 1700 rows, pa-amg from there)")
      ->capture_default_str();
  app.add_option("--threads", o.threads, "OpenMP threads (default: OMP_NUM_THREADS)")
      ->check(CLI::PositiveNumber);
  app.add_option("--coarse-size", o.coarse_size,
                 "PA-AMG: stop coarsening at this many rows (the last level is factorised)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--coarse-nonzeros", o.coarse_nonzeros,
                 "PA-AMG: ... and at most this many nonzeros")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--strength", o.strength, "PA-AMG: strong-coupling threshold beta")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--pairing-block-rows", o.pairing_block_rows,
                 "PA-AMG: pair inside blocks of about this many rows, in parallel (0: one block)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--symmetry", o.symmetry,
                 "PA-AMG: whether A is symmetric (auto: tested once at setup; symmetric or "
                 "nonsymmetric: taken as said, no test)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "symmetric", "nonsymmetric"}));
  app.add_option("--aggregation", o.aggregation,
                 "PA-AMG: pairwise (strongest coupling), quality (Napov-Notay: pairs of quality "
                 "below --quality-bound only) or auto (with --solver auto: quality for a "
                 "symmetric matrix, quality with the exact check for a non-symmetric one of at "
                 "most 10 nonzeros per row; pairwise otherwise)")
      ->capture_default_str()
      ->check(CLI::IsMember({"pairwise", "quality", "auto"}));
  app.add_option("--coarse-numbering", o.coarse_numbering,
                 "PA-AMG: the order of each coarse level's rows: first-row (the aggregates' first "
                 "fine rows), centroid (their mean fine row) or rcm (reverse Cuthill-McKee)")
      ->capture_default_str()
      ->check(CLI::IsMember({"first-row", "centroid", "rcm"}));
  app.add_option("--quality-bound", o.quality_bound,
                 "PA-AMG, --aggregation quality: kappa_bar, the largest accepted pair quality")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--quality-check", o.quality_check,
                 "PA-AMG, --aggregation quality: the second pass judges a union of two pairs by "
                 "the pair formula on the pair matrix (pair-matrix) or by its exact quality from "
                 "the level's entries (exact, AGMG's check: rejects lines of 4, mu 6.83, with "
                 "--quality-bound 6.5; docs/solver.md, \"BiCGSTAB flatness\")")
      ->capture_default_str()
      ->check(CLI::IsMember({"pair-matrix", "exact"}));
  app.add_option("--cycle-precision", o.cycle_precision,
                 "PA-AMG: the K-cycle reads the level matrices in single or double precision")
      ->capture_default_str()
      ->check(CLI::IsMember({"single", "double"}));
  app.add_option("--cycle-coefficients", o.cycle_coefficients,
                 "PA-AMG: the K-cycle's inner coefficients per input (adaptive) or fixed once "
                 "(a linear cycle: for BiCGSTAB on hard problems; --solver auto takes fixed "
                 "for a non-symmetric matrix, docs/solver.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"adaptive", "fixed"}));
  app.add_flag("--dry-run", o.dry_run,
               "print the expected peak memory from the file's header and stop (exit 2 if it "
               "does not fit the available memory)");
  app.add_flag("--skip-memory-check", o.skip_memory_check,
               "run even when the expected peak exceeds the available memory");
  app.add_flag("--json", o.json, "print one JSON object on one line instead of the text report");
  app.add_flag("-v,--verbose", o.verbosity, "solver progress on stderr (-vv: every iteration)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "pamg-solve: " << e.what() << " (see --help)\n";
    return exit_bad_input;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "pamg-solve: " << e.what() << '\n';
    return exit_bad_input;
  }
}
