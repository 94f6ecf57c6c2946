#pragma once
// Anderson acceleration (type II, Walker & Ni 2011) of a fixed-point iteration x <- g(x).
//
// Why: the frozen march (flow/frozen.hpp) is affine on a frozen layout, g(s) = J s + c, so the
// plain march is a power iteration on J and stalls (or diverges) when J's dominant eigenvalue
// reaches 1 (the tank at 3e4, docs/tank.md session 9), although the fixed point (I - J) s = c
// exists whenever 1 is not an eigenvalue of J. On an affine g, Anderson with unbounded depth
// reproduces GMRES on (I - J) s = c, one application of g per iteration; with depth m it is a
// sliding-window (truncated) version of it. It is used instead of GMRES itself because every
// iterate stays a state of the march (the torques and the change a step are monitored on it as
// on the plain march) and it needs no separate evaluation of c = g(0).
//
// Each call next(x, g(x)) takes f = g(x) - x, solves min |f - dF gamma| over the last m
// differences of f (in the weighted norm |v|^2 = sum (w_i v_i)^2, so that velocities and
// pressures count alike) and returns x+ = g(x) - dG gamma. Safeguard: the least-squares problem is
// solved by a Householder QR of the weighted dF; while the estimate |R_11|max / |R_ii|min of its
// condition exceeds condition_limit the oldest column is dropped (the step falls back to the
// plain one, x+ = g(x), when none is left). restart_growth: if |f| grows past that factor of
// the smallest |f| seen since the last restart, the history is cleared (a restart) and the step
// is the plain one.
#include <cstddef>
#include <deque>
#include <vector>

namespace pamg::mps::flow {

struct AndersonParams {
  int depth = 20;                  // m: differences kept (>= 1)
  double condition_limit = 1e10;   // drop the oldest difference above this condition estimate
  double restart_growth = 1e4;     // restart when |f| exceeds this factor of its minimum
};

class Anderson {
 public:
  // n: the state's length; weight: one per entry (empty: all 1). Throws pamg::Error on bad input.
  Anderson(std::size_t n, const AndersonParams& p, std::vector<double> weight = {});

  // The next iterate from x and g = g(x) (both of length n).
  std::vector<double> next(const std::vector<double>& x, const std::vector<double>& g);

  // Weighted |g(x) - x| of the last call.
  double residual() const { return residual_; }
  int columns() const { return static_cast<int>(df_.size()); }  // differences used by the last step
  long dropped() const { return dropped_; }                     // columns dropped by the condition test
  long restarts() const { return restarts_; }

 private:
  std::size_t n_;
  AndersonParams p_;
  std::vector<double> w_;
  std::deque<std::vector<double>> df_, dg_;  // weighted f differences, plain g differences
  std::vector<double> f_prev_, g_prev_;      // f weighted
  double residual_ = 0.0, best_ = 0.0;
  long dropped_ = 0, restarts_ = 0;
};

}  // namespace pamg::mps::flow
