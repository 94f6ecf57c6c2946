#pragma once
// Monte Carlo random walk (REFERENCE.md): X <- X + u(X) dt + sqrt(2 D dt) xi, xi ~ N(0, 1) per
// component, reflecting walls; no numerical diffusion, the reference of the mixing study.
// The drift uses Heun's predictor-corrector with the same Gaussian increment (weak order 2 for
// additive noise). The velocity is the grid's, interpolated as Pollock (1988) does for particle
// tracking on a staggered grid: u linear in x between a cell's two u faces, v linear in y, so
// the interpolated field is divergence-free in every cell and its normal component vanishes on
// the walls. Walkers enter through the inlet with the inflow's flux distribution and carry
// c = 1 when they start in the upper half; each one crossing the outlet is one sample.
#include <cstdint>
#include <span>
#include <vector>

#include "hybrid/flow.hpp"
#include "hybrid/mixing.hpp"

namespace pamg::mps::hybrid {

// Pollock interpolation of the MAC velocity at (x, y) in a fluid cell (zero elsewhere).
void pollock_velocity(const FlowField& f, double x, double y, double& u, double& v);

// Moves (x, y) by (dx, dy) and reflects it off the walls of the grid's solid cells (one axis
// at a time; a step must be shorter than a cell). The inlet plane x = 0 reflects too unless
// inlet_reflects is false (the hybrid's particles come from a buffer upstream of it).
void reflect_move(const ChannelGrid& g, double& x, double& y, double dx, double dy,
                  bool inlet_reflects = true);

class WalkerRng;

// One walker step: Heun drift in the Pollock velocity with one Gaussian increment of standard
// deviation sd per component, reflecting walls. True when it crossed the outlet x = L, with the
// crossing height (linear along the step) in y_cross. run_random_walk's step, shared with the
// thin-layer check (hybrid/thin_layer.hpp).
bool walker_step(const FlowField& flow, double dt, double sd, WalkerRng& rng, double& x, double& y,
                 double& y_cross);

struct RandomWalkParams {
  double peclet = 1e4;
  long long walkers = 40000;
  double courant = 0.25;      // dt = courant h / u_max
  int batches = 10;           // walker groups for the standard error
  int bins = 100;             // across the outlet
  std::uint64_t seed = 1;
  double max_time_factor = 200.0;  // give up on a walker after this many mean transit times
};

struct RandomWalkResult {
  OutletSamples samples;
  MixingMeasures measures;
  OutletProfile outlet;
  long long steps = 0;       // walker steps in all
  long long lost = 0;        // walkers given up (stuck near a wall beyond the time limit)
  double dt = 0.0;
  double seconds = 0.0;
  // The steady field as the walkers see it: per cell (nx * ny), the fraction of walker-steps
  // spent there by c = 1 walkers (NaN where no walker went).
  std::vector<double> field;
};

class HybridCheckpoints;  // hybrid/checkpoint.hpp

// checkpoints (optional): the walkers go in blocks between which it checkpoints and stops on a
// signal (the result does not depend on the blocks: per-walker streams, integer visit counts).
RandomWalkResult run_random_walk(const FlowField& flow, const RandomWalkParams& p,
                                 HybridCheckpoints* checkpoints = nullptr);

// A counter-based generator (splitmix64) with Box-Muller normals: every walker has its own
// stream from (seed, walker), so results do not depend on the thread count.
class WalkerRng {
 public:
  WalkerRng(std::uint64_t seed, std::uint64_t stream);
  double uniform();  // (0, 1)
  double normal();

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace pamg::mps::hybrid
