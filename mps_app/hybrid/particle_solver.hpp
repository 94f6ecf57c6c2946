#pragma once
// The seed's hybrid: the concentration carried by particles through the steady grid flow.
// Each step: Heun advection with the MLS velocity; walls reflect particles; samples at the
// outlet plane; removal beyond the outlet buffer and seeding in rows at the inlet buffer;
// mirrors and line of sight; LSMPS type-A diffusion (implicit through the library when
// D dt / l0^2 calls for it); Xu shifting with the concentration corrected by the LSMPS
// gradient (c += dr . grad c). Particles start on a lattice with the unmixed advected state
// (unmixed_concentration) and the outlet is sampled after `flow_throughs` mean transit times,
// for `sample_throughs` more: every step, the particles in the slab one spacing upstream of the
// outlet plane give c per bin, weighted by the grid's outflow through the bin (counting the
// crossing particles instead weights by the particle density, which the MLS velocity, not
// exactly divergence-free, and the shifting make uneven: reported as `crossings`).
#include <array>
#include <vector>

#include "hybrid/mixing.hpp"
#include "hybrid/particle_ops.hpp"
#include "hybrid/scene.hpp"

namespace pamg::mps::hybrid {

struct HybridRunParams {
  HybridParams hybrid;
  double peclet = 1e4;
  int bins = 100;
  bool progress = false;
};

struct HybridResult {
  OutletProfile outlet;
  MixingMeasures measures;     // particles in the slab [L - l0, L), weighted by the grid outflow
  MixingMeasures crossings;    // the particles crossing x = L, weighted by their count
  double seconds = 0.0;
  long long mean_particles = 0;
  double steps = 0;
  double dt = 0.0, l0 = 0.0;
  bool implicit = false;
  double diffusion_number = 0.0;  // D dt / l0^2
  SystemStats solves;
  long long fallbacks = 0, wall_corrections = 0;
  std::vector<std::array<double, 3>> field;  // the particles at the end (x, y, c)
};

class HybridCheckpoints;  // hybrid/checkpoint.hpp

// checkpoints (optional): resumes the loop, writes checkpoints, stops on a signal.
HybridResult run_hybrid(const FlowField& flow, const HybridRunParams& p,
                        HybridCheckpoints* checkpoints = nullptr);

// The inlet concentration of the streamline through `start` (traced back to x = 0).
double unmixed_concentration(const FlowField& flow, const Vec2& start);

}  // namespace pamg::mps::hybrid
