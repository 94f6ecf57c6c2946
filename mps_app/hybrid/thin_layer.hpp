#pragma once
// The thin-layer check of the mixing measure at high Pe (docs/mixing.md, "Session 15"). Where
// the layer between the two streams is thin against the channel, c is a function of the stream
// function psi and the time along the dividing streamline, and diffuses in psi with the
// diffusivity D |grad psi|^2 = D |u|^2: at the outlet c = Phi((psi - psi_d) / s) with
// s^2 = 2 D I, I = the integral of |u|^2 dt along the dividing streamline. The flow-weighted
// variance is then (1/Q) int (c - 1/2)^2 dpsi = 1/4 - s / (sqrt(pi) Q), so
//   M = 1 - sqrt(1 - 4 s / (sqrt(pi) Q)),
// a reference that needs only one D = 0 trace (no walkers, no particles). It checks whether the
// two methods' velocity interpolants (MC's Pollock, the hybrid's MLS) give the same I, and,
// with walkers started on the dividing streamline (their outlet psi spreads by s^2), MC's time
// step: far cheaper than the full M, whose walkers mostly carry c = 0 or 1 far from the layer.
#include <functional>
#include <vector>

#include "hybrid/flow.hpp"
#include "hybrid/graded.hpp"

namespace pamg::mps::hybrid {

// One D = 0 trace from (x0, y0) to the outlet plane x = L.
struct StreamlineTrace {
  bool reached = false;    // crossed x = L within the step limit
  double time = 0.0;       // arrival time at x = L
  double speed_sq = 0.0;   // I = int |u|^2 dt (trapezoid per step)
  double length = 0.0;     // the path's length
  double y_out = 0.0;      // crossing height
  double psi_in = 0.0, psi_out = 0.0;  // the grid's (Pollock's exact) stream function
  long long steps = 0;
};

using TraceVelocity = std::function<void(const Vec2g& x, Vec2g& u)>;
using TraceMove = std::function<void(Vec2g& x, const Vec2g& d)>;

// Heun steps of dt in `vel` (move applies a displacement: walls) until x >= L (the last step
// cut at the plane, linearly).
StreamlineTrace trace_streamline(const FlowField& flow, const StreamFunction& psi,
                                 const TraceVelocity& vel, const TraceMove& move, Vec2g start,
                                 double dt, long long max_steps = 10000000);

// M of the thin-layer model for s^2 = 2 D I and the flow rate Q.
double thin_layer_mixing_index(double diffusivity, double speed_sq, double flow_rate);

// Walkers started at (x0, y0) with MC's step (walker_step, seed and stream k as MC's walker k):
// the mean and variance of psi at their outlet crossing, with standard errors.
struct WalkerSpread {
  long long walkers = 0, crossed = 0;
  double mean_psi = 0.0, var_psi = 0.0, var_error = 0.0, mean_time = 0.0;
};
WalkerSpread walker_spread(const FlowField& flow, const StreamFunction& psi, double peclet,
                           double dt, long long walkers, Vec2g start, std::uint64_t seed = 1);

// The outlet M measured in psi by walkers started only in a band |psi0 - psi_d| < band around the
// dividing streamline (uniform in psi0: the inflow's flux distribution there), MC's step: outside
// the band c is 0 or 1 at the outlet too (band >> s), so only the band is sampled. The outlet
// psi in `bins` equal bins over the band; per bin the unbiased n/(n-1) c(1-c); the deficit
// int c (1 - c) dpsi gives M = 1 - sqrt(1 - 4 deficit / Q) (c mean 1/2). Standard error from
// `batches` walker groups (walker k in group k % batches). The full MC's continuous measure at
// a fraction of its walkers, since the full run spends most of them far from the layer.
struct BandMixing {
  long long walkers = 0, crossed = 0;
  double mixing_index = 0.0, error = 0.0, deficit = 0.0, escaped = 0.0;  // escaped: outside the bins
};
BandMixing band_mixing(const FlowField& flow, const StreamFunction& psi, double peclet, double dt,
                       long long walkers, double band, int bins, int batches = 10,
                       std::uint64_t seed = 1);

}  // namespace pamg::mps::hybrid
