// The C interface over pamg::Solver. No exception may cross the C boundary: every entry point
// catches everything and turns it into a return code plus a message for pamg_last_error().
//
// Return codes of pamg_solver_solve: 0 converged, 1 not converged, PAMG_C_INVALID_ARGUMENT (-1)
// for NULL pointers and out-of-range arguments, PAMG_C_FAILURE (-2) for a pamg::Error or any
// other failure inside the library (bad matrix, out of memory, ...).
#include "pamg/pamg.h"

#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <new>
#include <span>
#include <string>

#include "pamg/error.hpp"
#include "pamg/report.hpp"
#include "pamg/solver.hpp"
#include "pamg/vector_ops.hpp"

namespace {

constexpr int PAMG_C_INVALID_ARGUMENT = -1;
constexpr int PAMG_C_FAILURE = -2;

// Per thread, so that two threads with their own solvers do not read each other's messages.
thread_local std::string last_error;

// Thrown for argument checks, so that they get their own return code.
struct InvalidArgument {
  std::string what;
};

void require(bool ok, const char* function, const std::string& what) {
  if (!ok) throw InvalidArgument{std::string(function) + ": " + what};
}

// Runs body, mapping exceptions to codes; the message names the C function that failed.
template <typename Body>
int guarded(const char* function, Body body) noexcept {
  try {
    last_error.clear();
    return body();
  } catch (const InvalidArgument& e) {
    last_error = e.what;
    return PAMG_C_INVALID_ARGUMENT;
  } catch (const std::bad_alloc&) {
    last_error = std::string(function) + ": out of memory";
  } catch (const std::exception& e) {
    last_error = std::string(function) + ": " + e.what();
  } catch (...) {
    last_error = std::string(function) + ": unknown error";
  }
  return PAMG_C_FAILURE;
}

}  // namespace

struct pamg_solver {
  explicit pamg_solver(const pamg::CsrView& a) : solver(a, params) {}
  // What the caller asked for (the library's defaults, then the setters): a setter sets up
  // again from these, not from solver.params(), where `auto` has been resolved.
  pamg::Params params;
  pamg::Solver solver;
};

extern "C" {

pamg_solver* pamg_solver_create(int64_t n, const int64_t* row_ptr, const int32_t* col,
                                const double* val) {
  pamg_solver* created = nullptr;
  guarded("pamg_solver_create", [&] {
    const char* f = "pamg_solver_create";
    require(n > 0, f, "n = " + std::to_string(n) + " must be positive");
    require(n <= std::numeric_limits<pamg::index_t>::max(), f,
            "n = " + std::to_string(n) + " exceeds the 32-bit index limit");
    require(row_ptr != nullptr, f, "row_ptr is NULL");
    const auto rows = static_cast<std::size_t>(n);
    // Only row_ptr[0] and row_ptr[n] are read here: they give the lengths of col and val,
    // and the Solver validates the rest.
    require(row_ptr[0] == 0, f, "row_ptr[0] = " + std::to_string(row_ptr[0]) + ", must be 0");
    const int64_t nnz = row_ptr[rows];
    require(nnz >= 0, f, "row_ptr[n] = " + std::to_string(nnz) + " is negative");
    require(nnz == 0 || col != nullptr, f, "col is NULL");
    require(nnz == 0 || val != nullptr, f, "val is NULL");
    const auto count = static_cast<std::size_t>(nnz);
    const pamg::CsrView a{static_cast<pamg::index_t>(n), static_cast<pamg::index_t>(n),
                          std::span<const pamg::offset_t>(row_ptr, rows + 1),
                          std::span<const pamg::index_t>(col, count),
                          std::span<const double>(val, count)};
    created = new pamg_solver(a);  // the Solver copies the arrays
    return 0;
  });
  return created;
}

int pamg_solver_solve(pamg_solver* s, const double* b, double* x, double tol, int max_iter,
                      int* iterations, double* rel_residual) {
  return guarded("pamg_solver_solve", [&] {
    const char* f = "pamg_solver_solve";
    require(s != nullptr, f, "solver is NULL");
    require(b != nullptr, f, "b is NULL");
    require(x != nullptr, f, "x is NULL");
    require(std::isfinite(tol) && tol > 0.0, f, "tol = " + std::to_string(tol) + " must be positive");
    require(max_iter >= 0, f, "max_iter = " + std::to_string(max_iter) + " is negative");
    const pamg::CsrView a = s->solver.matrix();
    const auto n = static_cast<std::size_t>(a.rows);
    const std::span<const double> bs(b, n);
    const std::span<double> xs(x, n);
    require(pamg::all_finite(bs), f, "b holds NaN or Inf");
    require(pamg::all_finite(xs), f, "the initial guess x holds NaN or Inf");
    // The caller's tolerance and cap for this solve; Solver::solve resolves the automatic
    // method, undoes an equilibration and falls back from an unconverged unpreconditioned
    // solve (the library's default `auto`) as it does for C++ callers.
    pamg::KrylovParams& krylov = s->solver.mutable_params().krylov;
    krylov.tolerance = tol;
    krylov.max_iterations = max_iter;
    const pamg::SolveReport report = s->solver.solve(bs, xs);
    if (iterations != nullptr) *iterations = report.iterations;
    if (rel_residual != nullptr) *rel_residual = report.relative_residual;
    if (!report.converged)
      last_error = std::string(f) + ": not converged: " + std::string(pamg::to_string(report.reason));
    return report.converged ? 0 : 1;
  });
}

int pamg_solver_set_exact_quality(pamg_solver* s, int exact, double quality_bound) {
  return guarded("pamg_solver_set_exact_quality", [&] {
    const char* f = "pamg_solver_set_exact_quality";
    require(s != nullptr, f, "solver is NULL");
    require(exact == 0 || exact == 1, f, "exact = " + std::to_string(exact) + " must be 0 or 1");
    require(quality_bound == 0.0 || (std::isfinite(quality_bound) && quality_bound > 1.0), f,
            "quality_bound = " + std::to_string(quality_bound) +
                " must be 0 (keep the current bound) or a number > 1");
    pamg::Params p = s->params;
    pamg::AggregationParams& agg = p.hierarchy.aggregation;
    // On: quality pairing with the check, whatever the automatic rule would pick. Off: the
    // check off and the pairing left to the automatic rule.
    agg.kind = exact == 1 ? pamg::AggregationKind::quality : pamg::AggregationKind::automatic;
    agg.exact_quality = exact == 1;
    if (quality_bound != 0.0) agg.quality_bound = quality_bound;
    // A new setup from the matrix the solver holds (copied: the old solver owns it until the
    // new one replaces it); on failure the old solver stays as it was.
    pamg::Solver fresh(s->solver.matrix(), p);
    s->solver = std::move(fresh);
    s->params = p;
    return 0;
  });
}

void pamg_solver_destroy(pamg_solver* s) { delete s; }

const char* pamg_last_error(void) { return last_error.c_str(); }

}  // extern "C"
