#pragma once
// The seed's hybrid: the concentration carried by particles through the steady grid flow.
// Each step: Heun advection with the MLS velocity; walls reflect particles; samples at the
// outlet plane; removal beyond the outlet buffer and seeding in rows at the inlet buffer;
// mirrors and line of sight; LSMPS type-A diffusion (implicit through the library when
// D dt / l0^2 calls for it); Xu shifting, its coefficient bounded to a stable gain
// (shift_stability.hpp), with the concentration corrected by the LSMPS gradient
// (c += dr . grad c). Particles start on a lattice with the unmixed advected state
// (unmixed_concentration) and the outlet is sampled after `flow_throughs` mean transit times,
// for `sample_throughs` more: every step, the particles in the slab one spacing upstream of the
// outlet plane are samples weighted by their velocity (each stands for an equal volume); the
// particles crossing the plane, counted (MC's estimator), are reported as `crossings`, and the
// slab binned with the grid's outflow per bin (biased by the uneven rows) as `slab_grid_flux`.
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
  MixingMeasures measures;     // particles in the slab [L - l0, L), weighted by their velocity
  MixingMeasures crossings;    // the particles crossing x = L, weighted by their count
  MixingMeasures slab_grid_flux;  // the slab's bins weighted by the grid outflow (biased)
  OutletSamples slab;          // the slab's samples behind `measures`
  double seconds = 0.0;
  long long mean_particles = 0;
  double steps = 0;
  double dt = 0.0, l0 = 0.0;
  double l_min = 0.0;  // the finest lane's spacing (l0 when uniform)
  int lanes = 0;       // seeding lanes across the inlet
  bool implicit = false;
  double diffusion_number = 0.0;  // D dt / l0^2
  SystemStats solves;
  long long fallbacks = 0, wall_corrections = 0;
  double shift_beta = 0.0;          // Xu's coefficient used (stable_shift_beta of the scene's)
  double shift_rms = 0.0;           // RMS shift per step, in l0
  double shift_to_diffusion = 0.0;  // change of sum c (1 - c) by the shift over that by diffusion
  // Wall-clock seconds per phase of the run (summary.json's cost_*; docs/mixing.md, Cost):
  // the start (lattice, tracing back to the inlet), Heun advection with the walls, removal,
  // seeding and reordering, mirrors + neighbour search + line of sight, the LSMPS fits with
  // the diffusion step (and the implicit solve), the shift, the outlet samples. A resumed run
  // times only its own steps.
  struct Phases {
    double start = 0, advect = 0, bookkeeping = 0, neighbours = 0, diffusion = 0, shift = 0,
           sampling = 0;
  } phases;
  double particle_steps = 0.0;      // sum over the steps of the particles in the set
  std::vector<std::array<double, 3>> field;  // the particles at the end (x, y, c)
};

class HybridCheckpoints;  // hybrid/checkpoint.hpp

// checkpoints (optional): resumes the loop, writes checkpoints, stops on a signal.
HybridResult run_hybrid(const FlowField& flow, const HybridRunParams& p,
                        HybridCheckpoints* checkpoints = nullptr);

// The inlet concentration of the streamline through `start` (traced back to x = 0).
double unmixed_concentration(const FlowField& flow, const Vec2& start);

}  // namespace pamg::mps::hybrid
