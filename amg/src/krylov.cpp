// krylov_solve: checks the input, runs the chosen method (krylov_methods.hpp), checks the
// answer against the true residual b - A x (restarting while a restart gains, or naming the
// accuracy floor), and hands back no x worse than the initial guess. The workspace too.
#include "pamg/krylov.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "krylov_methods.hpp"
#include "pamg/error.hpp"
#include "pamg/huge_vector.hpp"
#include "pamg/vector_ops.hpp"
#include "parallel.hpp"

namespace pamg {
namespace {

using Span = std::span<double>;
using detail::kInitial;
using detail::kMethod;
using detail::kResidual;

// u || |b| + |A| |x| || / ||b||: the rounding error of one evaluation of b - A x, relative to b
// (SolveReport::accuracy_floor). One pass over A.
double floor_estimate(const CsrView& a, std::span<const double> b, std::span<const double> x,
                      double norm_b, Span w) {
#pragma omp parallel for schedule(static) if (a.rows > detail::kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) {
    double s = std::abs(b[i]);
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) s += std::abs(a.val[k] * x[a.col[k]]);
    w[i] = s;
  }
  return 0.5 * std::numeric_limits<double>::epsilon() * norm2(w) / norm_b;
}
// A true residual within this factor of the estimate counts as at the floor: the iteration's
// own rounding adds to that of the residual evaluation (measured: see docs/solver.md).
constexpr double kFloorMargin = 100.0;

}  // namespace

std::span<double> KrylovWorkspace::vector(std::size_t k, std::size_t n) {
  if (v_.size() <= k) v_.resize(k + 1);
  // Capacity, not size: time stepping changes n a little at every step (rows join and leave at
  // a free surface), and a reallocation there would fault the pages in again each solve.
  if (v_[k].size() < n) v_[k] = detail::HugeBuffer<double>(n + n / 16);
  return v_[k].span().first(n);
}

std::size_t KrylovWorkspace::bytes() const {
  std::size_t s = 0;
  for (const auto& v : v_) s += v.size() * sizeof(double);
  return s;
}

void krylov_solve(const CsrView& a, Preconditioner& m, std::span<const double> b,
                  std::span<double> x, const KrylovParams& p, SolveReport& report,
                  int verbosity) {
  KrylovWorkspace ws;
  krylov_solve(a, m, b, x, p, report, verbosity, ws);
}

void krylov_solve(const CsrView& a, Preconditioner& m, std::span<const double> b,
                  std::span<double> x, const KrylovParams& p, SolveReport& report,
                  int verbosity, KrylovWorkspace& ws) {
  const auto start = std::chrono::steady_clock::now();
  if (b.size() != static_cast<std::size_t>(a.rows) || x.size() != b.size())
    throw Error("solve: b has " + std::to_string(b.size()) + " entries and x " +
                std::to_string(x.size()) + ", the matrix " + std::to_string(a.rows) + " rows");
  if (!(p.tolerance > 0) || p.max_iterations < 0)
    throw Error("solve: tolerance must be > 0 and max_iterations >= 0");
  if (!all_finite(b)) throw Error("solve: the right-hand side holds NaN or Inf");
  if (!all_finite(x)) throw Error("solve: the initial guess holds NaN or Inf");
  report.iterations = 0;
  report.residual_history.clear();
  report.converged = false;
  const double norm_b = norm2(b);
  if (norm_b == 0) {  // the solution of A x = 0 is x = 0
    fill(x, 0.0);
    report.converged = true;
    report.reason = StopReason::converged;
    report.relative_residual = 0;
    report.residual_history.push_back(0);
    report.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return;
  }
  detail::Monitor mon(norm_b, p, report, verbosity);
  const Span r = ws.vector(kResidual, b.size());
  // A failed solve must not hand back something worse than it was given: keep x0 to restore.
  // The usual initial guess, zero, is not copied (one vector less to touch per solve).
  const bool zero_guess = std::all_of(x.begin(), x.end(), [](double v) { return v == 0.0; });
  std::span<const double> x0;
  if (!zero_guess) {
    const Span saved = ws.vector(kInitial, x.size());
    copy(x, saved);
    x0 = saved;
  }
  // b - A x, which the method starts from (krylov_methods.hpp); b itself for a zero guess
  // (bitwise: each row's sum of products with zeros is zero), without a pass over A.
  if (zero_guess)
    copy(b, r);
  else
    residual(a, b, x, r);
  const double initial_residual = norm2(r) / norm_b;
  // The recursive residual of a Krylov method can drift from the true one; a solve that
  // claims convergence is checked against b - A x and restarted from there while a restart
  // still gains (2x per restart, at most kRestarts times). When the method converges on its
  // own residual and the true one no longer follows, the true residual is at its rounding floor.
  constexpr int kRestarts = 4;
  double last_true = INFINITY;
  for (int attempt = 0; attempt <= kRestarts; ++attempt) {
    report.reason = StopReason::max_iterations;
    switch (p.method) {
      case KrylovMethod::automatic:  // resolved by pamg::Solver; called directly: BiCGSTAB
      case KrylovMethod::bicgstab: detail::bicgstab(a, m, b, x, mon, ws); break;
      case KrylovMethod::cg: detail::cg(a, m, b, x, mon, ws); break;
      case KrylovMethod::fcg: detail::fcg(a, m, b, x, mon, ws); break;
      case KrylovMethod::gcr: detail::gcr(a, m, b, x, p.restart, mon, ws); break;
    }
    residual(a, b, x, r);  // also the next attempt's starting residual
    report.relative_residual = norm2(r) / norm_b;
    if (report.reason != StopReason::converged) break;
    if (report.relative_residual <= p.tolerance) break;
    report.reason = StopReason::accuracy_floor;
    if (!(report.relative_residual < 0.5 * last_true)) break;  // the restart gained nothing
    last_true = report.relative_residual;
    if (report.iterations >= p.max_iterations) break;
    if (verbosity >= 1)
      std::fprintf(stderr, "pamg: true residual %.3e above tolerance, restarting\n",
                   report.relative_residual);
  }
  report.converged = report.reason == StopReason::converged &&
                     report.relative_residual <= p.tolerance;
  if (!std::isfinite(report.relative_residual)) report.reason = StopReason::not_finite;
  if (!report.converged && !(report.relative_residual <= initial_residual)) {
    if (zero_guess)  // diverged (or NaN): the initial guess is the better answer
      fill(x, 0.0);
    else
      copy(x0, x);
    report.relative_residual = initial_residual;
  }
  if (!report.converged) {  // the floor at the x handed back
    report.accuracy_floor = floor_estimate(a, b, x, norm_b, ws.vector(kMethod, b.size()));
    // An iterate that stopped moving with its true residual near the floor has reached it.
    if (report.reason == StopReason::stagnation &&
        report.relative_residual <= kFloorMargin * report.accuracy_floor)
      report.reason = StopReason::accuracy_floor;
  }
  report.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace pamg
