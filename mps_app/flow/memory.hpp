#pragma once
// The flow solver's memory before a run: a tank of 2x10^5 particles needs gigabytes (each
// particle couples to ~125 neighbours in 3D), so a run that cannot fit is refused before it
// starts instead of being killed by the kernel during its first setup.
#include <string>

namespace pamg::mps::flow {

struct FlowMemoryEstimate {
  bool known = false;  // false: no model for the backend (a direct factorisation's fill-in)
  double bytes = 0.0;  // expected peak resident set of the whole run
  double base = 0.0;   // of which the process and the application before any particle
  std::string detail;  // the parts, for the message
};

// For `particles` fluid particles with operator radius `radius` (in l0) in `dimension` 2 or 3,
// holding `systems` implicit systems of one row per particle with `backend` between steps (the
// flow solver: viscous and pressure; the hybrid's diffusion: one, or none when it is explicit);
// conservative_weights: the step's pressure force is FlowParams::pressure_force = conservative
// (the weights' solve at the first step and the weights kept: flow/conservative_gradient.hpp).
FlowMemoryEstimate estimate_flow_memory(int dimension, long long particles, double radius,
                                        const std::string& backend, int threads, int systems = 2,
                                        bool conservative_weights = false);

}  // namespace pamg::mps::flow
