#pragma once
// The stop-reason logic of the Krylov methods (krylov_*.cpp): one Monitor per krylov_solve
// records each iteration's relative residual and decides when a method stops and why
// (SolveReport::reason). The methods add only their own breakdowns.
#include <cmath>
#include <cstdio>
#include <limits>

#include "pamg/params.hpp"
#include "pamg/report.hpp"

namespace pamg::detail {

// Tracks the relative residual of an iteration: history, convergence, stagnation.
//
// Stagnation is judged on the iterate, not on the residual: the residual of BiCGSTAB (above all
// unpreconditioned, on large problems) can stay above an early best for hundreds of iterations
// and then converge, so a "no new best residual" window stops methods that are still converging
// (it stopped unpreconditioned BiCGSTAB at 10^6 after 55 of about 2000 iterations). An iterate
// whose updates fall below rounding (||dx|| <= eps ||x||) for kStillIterations in a row no
// longer changes, whatever its residual does: that is stagnation (MATLAB's bicgstab uses the
// same test). The residual window stays available as an option (stagnation_window > 0).
class Monitor {
 public:
  Monitor(double norm_b, const KrylovParams& p, SolveReport& report, int verbosity)
      : norm_b_(norm_b), p_(p), report_(report), verbosity_(verbosity) {}

  // Records the residual norm of iteration `report.iterations`; returns true to stop.
  bool record(double norm_r) {
    const double rel = norm_r / norm_b_;
    report_.residual_history.push_back(rel);
    if (verbosity_ >= 2)
      std::fprintf(stderr, "pamg: iteration %4d  relative residual %.3e\n", report_.iterations, rel);
    if (!std::isfinite(rel)) return stop(StopReason::not_finite);
    if (rel <= p_.tolerance) return stop(StopReason::converged);
    if (rel < best_) {
      best_ = rel;
      best_iteration_ = report_.iterations;
    } else if (p_.stagnation_window > 0 &&
               report_.iterations - best_iteration_ >= p_.stagnation_window) {
      return stop(StopReason::stagnation);
    }
    if (report_.iterations >= p_.max_iterations) return stop(StopReason::max_iterations);
    return false;
  }
  // The update of x in this iteration: norms[0] = ||dx||^2, norms[1] = ||x||^2 (axpy2_norms).
  // Returns true to stop.
  bool moved(const double* norms) {
    constexpr double eps = std::numeric_limits<double>::epsilon();
    if (norms[0] <= eps * eps * norms[1]) {
      if (++still_ >= kStillIterations) return stop(StopReason::stagnation);
    } else {
      still_ = 0;
    }
    return false;
  }
  bool converged(double norm_r) const { return norm_r / norm_b_ <= p_.tolerance; }
  bool stop(StopReason r) {
    report_.reason = r;
    return true;
  }
  bool tick() {  // one more iteration; false when the cap is reached
    return ++report_.iterations <= p_.max_iterations;
  }

 private:
  static constexpr int kStillIterations = 3;
  double norm_b_;
  const KrylovParams& p_;
  SolveReport& report_;
  int verbosity_;
  double best_ = INFINITY;
  int best_iteration_ = 0;
  int still_ = 0;
};

inline bool finite(double v) { return std::isfinite(v); }

}  // namespace pamg::detail
