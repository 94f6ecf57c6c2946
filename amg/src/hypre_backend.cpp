// hypre BoomerAMG as the preconditioner of hypre's own ParCSR BiCGSTAB, on one MPI process.
//
// What is measured, so that the comparison with pa-amg is like for like:
// - setup_seconds: HYPRE_ParCSRBiCGSTABSetup, which runs HYPRE_BoomerAMGSetup. The copy of the
//   CSR into hypre's IJ/ParCSR format is left out (it is a format conversion a hypre user
//   would not pay); at verbosity >= 1 its time is printed on stderr. Leaving it out favours
//   hypre, never us.
// - solve_seconds: copying b and x into hypre's vectors, HYPRE_ParCSRBiCGSTABSolve, copying x
//   back.
// - relative_residual: recomputed from the returned x with pamg::residual on our copy of A.
// - residual_history: hypre's BiCGSTAB keeps the norm of its (recursive) residual per iteration
//   when logging is on; we read that array from hypre's BiCGSTAB data (krylov.h, an installed
//   but internal header) and divide by ||b||. The last entry is replaced by the recomputed one.
// - hierarchy: levels and operator complexity from hypre's ParAMGData (_hypre_parcsr_ls.h);
//   memory_bytes counts the level matrices only (not interpolation or work vectors).
// - threads: libHYPRE is used as built. Debian's 2.26 is built without OpenMP
//   (HYPRE_USING_OPENMP undefined), so it runs on one thread whatever OMP_NUM_THREADS says; a
//   build with OpenMP follows omp_get_max_threads(), as our kernels do.
#include "hypre_backend.hpp"

#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

// clang-format off
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_ls.h>  // hypre_ParAMGData (levels), krylov.h (hypre_BiCGSTABData)
// clang-format on

#include "backend_detail.hpp"
#include "pamg/error.hpp"

namespace pamg::detail {
namespace {

void check(HYPRE_Int ierr, const char* what) {
  if (ierr != 0) {
    char msg[256] = {};
    HYPRE_DescribeError(ierr, msg);
    HYPRE_ClearAllErrors();
    throw Error(std::string("boomeramg: ") + what + " failed (hypre error " +
                std::to_string(ierr) + ": " + msg + ")");
  }
}

// MPI and hypre are initialised once per process, on first use, so that programs that never
// touch hypre do not start MPI. MPI_Finalize is left to process exit (allowed for a singleton
// process; hypre objects may outlive any finalisation point we could pick).
void ensure_initialised() {
  static std::once_flag once;
  std::call_once(once, [] {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int finalised = 0;
      MPI_Finalized(&finalised);
      if (finalised) throw Error("boomeramg: MPI has already been finalised in this process");
      if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw Error("boomeramg: MPI_Init failed");
    }
    check(HYPRE_Init(), "HYPRE_Init");
  });
#ifdef HYPRE_USING_OPENMP
  // hypre sizes its parallel regions with its own counter: keep it equal to ours.
  hypre_SetNumThreads(omp_get_max_threads());
#endif
}

// The hypre objects of one setup; destroyed together, in reverse order of creation.
struct HypreState {
  HYPRE_IJMatrix ij_a = nullptr;
  HYPRE_IJVector ij_b = nullptr;
  HYPRE_IJVector ij_x = nullptr;
  HYPRE_ParCSRMatrix a = nullptr;
  HYPRE_ParVector b = nullptr;
  HYPRE_ParVector x = nullptr;
  HYPRE_Solver krylov = nullptr;
  bool pcg = false;  // krylov is a ParCSRPCG, else a ParCSRBiCGSTAB
  HYPRE_Solver amg = nullptr;

  HypreState() = default;
  HypreState(const HypreState&) = delete;
  HypreState& operator=(const HypreState&) = delete;
  ~HypreState() {
    if (krylov) (pcg ? HYPRE_ParCSRPCGDestroy : HYPRE_ParCSRBiCGSTABDestroy)(krylov);
    if (amg) HYPRE_BoomerAMGDestroy(amg);
    if (ij_x) HYPRE_IJVectorDestroy(ij_x);
    if (ij_b) HYPRE_IJVectorDestroy(ij_b);
    if (ij_a) HYPRE_IJMatrixDestroy(ij_a);
  }
};

HYPRE_IJVector make_vector(HYPRE_BigInt n, HYPRE_ParVector& par) {
  HYPRE_IJVector v = nullptr;
  check(HYPRE_IJVectorCreate(MPI_COMM_WORLD, 0, n - 1, &v), "HYPRE_IJVectorCreate");
  check(HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR), "HYPRE_IJVectorSetObjectType");
  check(HYPRE_IJVectorInitialize(v), "HYPRE_IJVectorInitialize");
  check(HYPRE_IJVectorAssemble(v), "HYPRE_IJVectorAssemble");
  void* obj = nullptr;
  check(HYPRE_IJVectorGetObject(v, &obj), "HYPRE_IJVectorGetObject");
  par = static_cast<HYPRE_ParVector>(obj);
  return v;
}

// One process owns every row, so the local vector is the whole vector: copy straight into
// and out of its storage instead of going through IJVectorSetValues with an index array.
std::span<double> local_data(HYPRE_ParVector v) {
  auto* par = reinterpret_cast<hypre_ParVector*>(v);
  hypre_Vector* local = hypre_ParVectorLocalVector(par);
  return {hypre_VectorData(local), static_cast<std::size_t>(hypre_VectorSize(local))};
}

class BoomerAmgBackend final : public Backend {
 public:
  BoomerAmgBackend(std::string name, const BoomerAmgOptions& options, const Params& params)
      : name_(std::move(name)), options_(options), params_(params) {
    // automatic (the library's default since session 11): BiCGSTAB, hypre's default as before.
    if (params_.krylov.method == KrylovMethod::automatic) params_.krylov.method = KrylovMethod::bicgstab;
    if (params_.krylov.method != KrylovMethod::bicgstab && params_.krylov.method != KrylovMethod::cg)
      throw Error("backend " + name_ + ": only the Krylov methods bicgstab, cg and auto (bicgstab) are wired to hypre (got " +
                  std::string(to_string(params_.krylov.method)) + ")");
    if (!(params_.krylov.tolerance > 0.0) || params_.krylov.max_iterations < 1)
      throw Error("backend " + name_ + ": the tolerance must be > 0 and max_iterations >= 1");
    if (!(options_.strong_threshold > 0.0 && options_.strong_threshold < 1.0))
      throw Error("backend " + name_ + ": the strong threshold must lie in (0, 1)");
    ensure_initialised();
  }

  std::string_view name() const override { return name_; }

  void setup(const CsrView& a) override {
    check_matrix(a);
    matrix_ = copy(a);
    build();
  }

  void setup(CsrMatrix&& a) override {
    check_matrix(a.view());
    matrix_ = std::move(a);
    build();
  }

  SolveReport solve(std::span<const double> b, std::span<double> x) override {
    const CsrView a = matrix_.view();
    check_solve_args(name_, state_ != nullptr, a, b, x);
    SolveReport report;
    report.setup_seconds = setup_seconds_;
    report.hierarchy = info_;
    HYPRE_ClearAllErrors();

    Stopwatch clock;
    std::ranges::copy(b, local_data(state_->b).begin());
    std::ranges::copy(x, local_data(state_->x).begin());
    // A non-convergence flag is expected here (the inner V-cycle, with tol 0, never "converges";
    // the outer may hit max_iterations): the decision is taken from the recomputed residual.
    const HYPRE_Int ierr =
        state_->pcg ? HYPRE_ParCSRPCGSolve(state_->krylov, state_->a, state_->b, state_->x)
                    : HYPRE_ParCSRBiCGSTABSolve(state_->krylov, state_->a, state_->b, state_->x);
    std::ranges::copy(local_data(state_->x), x.begin());
    report.solve_seconds = clock.seconds();
    if (ierr != 0 && !HYPRE_CheckError(ierr, HYPRE_ERROR_CONV)) check(ierr, "HYPRE_ParCSRBiCGSTABSolve");
    HYPRE_ClearAllErrors();

    HYPRE_Int iterations = 0;
    if (state_->pcg)
      HYPRE_ParCSRPCGGetNumIterations(state_->krylov, &iterations);
    else
      HYPRE_ParCSRBiCGSTABGetNumIterations(state_->krylov, &iterations);
    report.iterations = static_cast<int>(iterations);
    report.relative_residual = recomputed_relative_residual(a, b, x);
    report.residual_history = history(b, report.iterations, report.relative_residual);

    // hypre's BiCGSTAB stops early without saying which scalar vanished: a breakdown.
    classify_stop(report, params_.krylov.tolerance, params_.krylov.max_iterations);
    if (params_.verbosity >= 1) std::fprintf(stderr, "%s: %s\n", name_.c_str(), report.summary().c_str());
    return report;
  }

 private:
  void check_matrix(const CsrView& a) {
    state_.reset();  // a failed setup leaves the backend unusable rather than on the old matrix
    matrix_ = CsrMatrix{};
    validate(a);     // hypre checks little; a bad matrix must fail here, with our message
    if (a.nnz() > INT_MAX)
      throw Error("backend " + name_ + ": " + std::to_string(a.nnz()) +
                  " nonzeros exceed hypre's 32-bit HYPRE_Int (this libHYPRE has no BIGINT)");
  }

  void build() {
    state_ = std::make_unique<HypreState>();
    HYPRE_ClearAllErrors();

    Stopwatch convert_clock;
    assemble(matrix_.view());
    const double convert_seconds = convert_clock.seconds();

    configure();
    Stopwatch clock;
    if (state_->pcg)
      check(HYPRE_ParCSRPCGSetup(state_->krylov, state_->a, state_->b, state_->x),
            "HYPRE_ParCSRPCGSetup (BoomerAMG setup)");
    else
      check(HYPRE_ParCSRBiCGSTABSetup(state_->krylov, state_->a, state_->b, state_->x),
            "HYPRE_ParCSRBiCGSTABSetup (BoomerAMG setup)");
    setup_seconds_ = clock.seconds();
    info_ = hierarchy_info();

    if (params_.verbosity >= 1)
      std::fprintf(stderr,
                   "%s: CSR -> ParCSR %.3f s, setup %.3f s, %zu levels, operator complexity "
                   "%.3f, hypre threads %d\n",
                   name_.c_str(), convert_seconds, setup_seconds_, info_.levels.size(),
                   info_.operator_complexity, hypre_threads());
  }

  static int hypre_threads() {
#ifdef HYPRE_USING_OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
  }

  void assemble(const CsrView& a) {
    const HYPRE_BigInt n = a.rows;
    check(HYPRE_IJMatrixCreate(MPI_COMM_WORLD, 0, n - 1, 0, n - 1, &state_->ij_a),
          "HYPRE_IJMatrixCreate");
    check(HYPRE_IJMatrixSetObjectType(state_->ij_a, HYPRE_PARCSR), "HYPRE_IJMatrixSetObjectType");
    std::vector<HYPRE_Int> row_sizes(static_cast<std::size_t>(n));
    std::vector<HYPRE_BigInt> rows(static_cast<std::size_t>(n));
    for (index_t i = 0; i < a.rows; ++i) {
      row_sizes[i] = static_cast<HYPRE_Int>(a.row_ptr[i + 1] - a.row_ptr[i]);
      rows[i] = i;
    }
    // Exact sizes: without them hypre grows its rows entry by entry, which dominates assembly.
    const std::vector<HYPRE_Int> offd_sizes(static_cast<std::size_t>(n), 0);
    check(HYPRE_IJMatrixSetDiagOffdSizes(state_->ij_a, row_sizes.data(), offd_sizes.data()),
          "HYPRE_IJMatrixSetDiagOffdSizes");
    check(HYPRE_IJMatrixInitialize(state_->ij_a), "HYPRE_IJMatrixInitialize");
    static_assert(sizeof(HYPRE_BigInt) == sizeof(index_t) && sizeof(HYPRE_Complex) == sizeof(double),
                  "the column and value arrays are handed to hypre without conversion");
    check(HYPRE_IJMatrixSetValues(state_->ij_a, static_cast<HYPRE_Int>(n), row_sizes.data(),
                                  rows.data(), reinterpret_cast<const HYPRE_BigInt*>(a.col.data()),
                                  a.val.data()),
          "HYPRE_IJMatrixSetValues");
    check(HYPRE_IJMatrixAssemble(state_->ij_a), "HYPRE_IJMatrixAssemble");
    void* obj = nullptr;
    check(HYPRE_IJMatrixGetObject(state_->ij_a, &obj), "HYPRE_IJMatrixGetObject");
    state_->a = static_cast<HYPRE_ParCSRMatrix>(obj);
    state_->ij_b = make_vector(n, state_->b);
    state_->ij_x = make_vector(n, state_->x);
  }

  void configure() {
    HypreState& s = *state_;
    check(HYPRE_BoomerAMGCreate(&s.amg), "HYPRE_BoomerAMGCreate");
    if (options_.comparison_settings) {
      HYPRE_BoomerAMGSetCoarsenType(s.amg, 10);   // HMIS
      HYPRE_BoomerAMGSetInterpType(s.amg, 6);     // extended+i
      HYPRE_BoomerAMGSetPMaxElmts(s.amg, 4);      // at most 4 interpolation weights per row
      HYPRE_BoomerAMGSetRelaxType(s.amg, 6);      // hybrid symmetric Gauss-Seidel, all levels...
      HYPRE_BoomerAMGSetCycleRelaxType(s.amg, 9, 3);  // ...but Gaussian elimination on the
                                                      // coarsest, as our direct coarse solve
      HYPRE_BoomerAMGSetNumSweeps(s.amg, 1);
      HYPRE_BoomerAMGSetStrongThreshold(s.amg, options_.strong_threshold);
    }
    // A preconditioner is one cycle with no convergence test, in both configurations: hypre's
    // own default (20 cycles, tol 1e-7) is meant for BoomerAMG as a standalone solver.
    HYPRE_BoomerAMGSetMaxIter(s.amg, 1);
    HYPRE_BoomerAMGSetTol(s.amg, 0.0);
    HYPRE_BoomerAMGSetPrintLevel(s.amg, params_.verbosity >= 2 ? 1 : 0);

    if (params_.krylov.method == KrylovMethod::cg) {
      // PCG for symmetric matrices: the 2-norm test ||r|| <= tol ||b||, as ours.
      s.pcg = true;
      check(HYPRE_ParCSRPCGCreate(MPI_COMM_WORLD, &s.krylov), "HYPRE_ParCSRPCGCreate");
      HYPRE_PCGSetTwoNorm(s.krylov, 1);
      HYPRE_PCGSetRelChange(s.krylov, 0);
      HYPRE_PCGSetTol(s.krylov, params_.krylov.tolerance);
      HYPRE_PCGSetAbsoluteTol(s.krylov, 0.0);
      HYPRE_PCGSetMaxIter(s.krylov, params_.krylov.max_iterations);
      HYPRE_PCGSetPrintLevel(s.krylov, params_.verbosity >= 2 ? 2 : 0);
      check(HYPRE_ParCSRPCGSetPrecond(s.krylov, HYPRE_BoomerAMGSolve, HYPRE_BoomerAMGSetup, s.amg),
            "HYPRE_ParCSRPCGSetPrecond");
      return;
    }
    check(HYPRE_ParCSRBiCGSTABCreate(MPI_COMM_WORLD, &s.krylov), "HYPRE_ParCSRBiCGSTABCreate");
    // hypre stops on ||r|| <= max(atol, tol ||b||): the same test as ours with atol = 0.
    HYPRE_ParCSRBiCGSTABSetTol(s.krylov, params_.krylov.tolerance);
    HYPRE_ParCSRBiCGSTABSetAbsoluteTol(s.krylov, 0.0);
    HYPRE_ParCSRBiCGSTABSetMaxIter(s.krylov, params_.krylov.max_iterations);
    HYPRE_ParCSRBiCGSTABSetLogging(s.krylov, 1);  // keeps the residual norms for the history
    HYPRE_ParCSRBiCGSTABSetPrintLevel(s.krylov, params_.verbosity >= 2 ? 2 : 0);
    check(HYPRE_ParCSRBiCGSTABSetPrecond(s.krylov, HYPRE_BoomerAMGSolve, HYPRE_BoomerAMGSetup,
                                         s.amg),
          "HYPRE_ParCSRBiCGSTABSetPrecond");
  }

  HierarchyInfo hierarchy_info() const {
    HierarchyInfo info;
    auto* amg = reinterpret_cast<hypre_ParAMGData*>(state_->amg);
    const int levels = hypre_ParAMGDataNumLevels(amg);
    hypre_ParCSRMatrix** a_array = hypre_ParAMGDataAArray(amg);
    if (levels < 1 || a_array == nullptr) return info;  // left empty: nothing to report
    double rows = 0.0, nnz = 0.0;
    for (int k = 0; k < levels; ++k) {
      hypre_ParCSRMatrix* a = a_array[k];
      LevelInfo l;
      l.rows = hypre_ParCSRMatrixGlobalNumRows(a);
      l.nnz = hypre_CSRMatrixNumNonzeros(hypre_ParCSRMatrixDiag(a)) +
              hypre_CSRMatrixNumNonzeros(hypre_ParCSRMatrixOffd(a));
      l.memory_bytes = static_cast<std::size_t>(l.nnz) * (sizeof(HYPRE_Complex) + sizeof(HYPRE_Int)) +
                       static_cast<std::size_t>(l.rows + 1) * sizeof(HYPRE_Int);
      rows += static_cast<double>(l.rows);
      nnz += static_cast<double>(l.nnz);
      info.memory_bytes += l.memory_bytes;
      info.levels.push_back(l);
    }
    info.grid_complexity = rows / static_cast<double>(info.levels.front().rows);
    info.operator_complexity = nnz / static_cast<double>(info.levels.front().nnz);
    return info;
  }

  std::vector<double> history(std::span<const double> b, int iterations, double final_rel) const {
    double nb = 0.0;
    for (double v : b) nb += v * v;
    nb = std::sqrt(nb);
    std::vector<double> h;
    const auto* data = state_->pcg ? nullptr : reinterpret_cast<const hypre_BiCGSTABData*>(state_->krylov);
    if (data != nullptr && data->norms != nullptr && nb > 0.0) {
      for (int i = 0; i <= std::min(iterations, params_.krylov.max_iterations); ++i)
        h.push_back(data->norms[i] / nb);
    }
    if (h.empty()) h.push_back(1.0);
    if (iterations > 0) {
      if (h.size() < 2) h.push_back(final_rel);
      else h.back() = final_rel;
    }
    return h;
  }

  std::string name_;
  BoomerAmgOptions options_;
  Params params_;
  CsrMatrix matrix_;  // our copy: the caller's arrays may go away after setup()
  std::unique_ptr<HypreState> state_;
  double setup_seconds_ = 0.0;
  HierarchyInfo info_;
};

}  // namespace

std::unique_ptr<Backend> make_boomeramg_backend(std::string name, const BoomerAmgOptions& options,
                                                const Params& params) {
  return std::make_unique<BoomerAmgBackend>(std::move(name), options, params);
}

}  // namespace pamg::detail
