#pragma once
// The hybrid mixing scene: the channel, the flow, and the parameters of the three concentration
// solvers, with the defaults beside them (scenes/hybrid.toml lists them all). load_scene reads
// a TOML file over the defaults and rejects unknown keys; the command line overrides the file.
#include <string>

#include "hybrid/flow.hpp"
#include "hybrid/fvm_concentration.hpp"
#include "hybrid/geometry.hpp"
#include "hybrid/random_walk.hpp"

namespace pamg::mps::hybrid {

enum class Method { hybrid, fvm, fvm2, mc };
std::string to_string(Method m);
Method parse_method(const std::string& s);

struct HybridParams {
  int particles_per_width = 16;   // l0 = w / this
  // Graded particles (hybrid/graded.hpp, docs/mixing.md): 0 for the uniform l0; else the
  // spacing is w / this within fine_band outlet layers sqrt(D T) (T = the path length / U) of
  // the inlet's middle, growing by `grading` per lane to l0 beyond.
  int fine_particles_per_width = 0;
  double fine_band = 2.5;
  double grading = 1.25;
  // Graded: shift only the particles whose neighbours all have their spacing (none at the
  // grading between lanes of different spacings).
  bool shift_uniform_only = false;
  // Graded: each shift projected on the flow direction at the particle, so that it moves only
  // along its lane (streamline) and not across the layer (docs/mixing.md, "Why 1e5 and 1e6").
  bool shift_along_flow = false;
  double shift_across = 0.0;  // with shift_along_flow: the share of the cross-flow part kept
  // With shift_along_flow, >= 0: the share kept outside the mixing layer (c = 0, 1), blended to
  // shift_across inside it (c = 0.5) by the concentration (graded.hpp); < 0: off.
  double shift_across_far = -1.0;
  // Graded: start with every lane's particles where its seeding would have left them (the lane's
  // streamline traced from the inlet, graded.hpp lane_start) instead of lattices of the target
  // spacing, which cross the lanes (docs/mixing.md, "Pe 1e6: a lane-keeping start"). The
  // uniform hybrid (no fine_particles_per_width) keeps its lattice start: one scene then serves
  // every Pe (scenes/hybrid_study_lane_start.toml).
  bool lane_start = false;
  // dt = courant max(l0, h) / u_max, h the flow grid's cell: the step follows the coarser of the
  // two resolutions, since the velocity (Heun, a smooth steady field) varies on the grid's scale
  // and the explicit diffusion number D dt / l0^2 stays small at high Pe (docs/mixing.md, Cost).
  double courant = 1.0;
  double re = 3.1;                // LSMPS radius in l0
  double shift_beta = 0.04;       // Xu et al. 2009; bounded by stable_shift_beta at run time
  double implicit_threshold = 0.05;  // implicit diffusion when D dt / l0^2 exceeds this
  double flow_throughs = 1.2;     // simulated time before sampling, in mean transit times
  double sample_throughs = 0.6;   // sampling window, in mean transit times
  int batches = 10;               // time windows for the standard error
  std::string solver = "pa-amg";  // implicit diffusion
  double tolerance = 1e-10;
  int velocity_table = 4;         // MLS velocity tabulated at h / this (0: MLS per particle)
};

struct Scene {
  ChannelParams channel;
  int resolution = 16;        // [grid] cells per channel width
  FlowParams flow;
  double peclet = 1e4;        // [concentration] U w / D
  Limiter limiter = Limiter::van_leer;  // fvm2
  std::string concentration_solver = "pa-amg";
  int outlet_bins = 100;      // the common outlet partition of every method's measure
  RandomWalkParams mc;        // [mc]
  HybridParams hybrid;        // [hybrid]

  void validate() const;  // throws pamg::Error naming the parameter out of range
};

Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& text, const std::string& source_name);

}  // namespace pamg::mps::hybrid
