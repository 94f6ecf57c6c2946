#pragma once
// A flow step on a frozen layout: the particles are put back where they were after the step
// (an Eulerian cloud: no advection, no shifting), their velocities and pressures kept. Marched
// in pseudo-time with FlowParams::incremental, its fixed point is the discrete steady Stokes
// flow of the walls as they stand (their mirrors still carry the bodies' velocities): the
// broadside disk (verify rotating-disk --broadside) and the tank's frozen-rotor evaluation
// (tank/quasi_static.hpp) take the same step.
#include <vector>

#include "flow/projection.hpp"

namespace pamg::mps::flow {

struct FrozenStepInfo {
  FlowStepInfo step;
  double max_change = 0.0;  // largest |u^{n+1} - u^n| over the particles not prescribed
  std::size_t max_at = 0;   // the particle where it is (where a growing mode sits)
};

// One step of `solver`, then its particles back at `layout` (the solver's particle count).
template <int D>
FrozenStepInfo frozen_step(FlowSolver<D>& solver, const std::vector<Vec<D>>& layout,
                           const std::vector<std::uint8_t>& prescribed = {});

// The frozen march's state, for a fixed-point solve of it (flow/anderson.hpp): the step reads
// u^n (the viscous predictor's start) and p^n (its gradient enters the incremental predictor),
// so both, as D velocity components and the pressure per particle.
template <int D>
std::vector<double> frozen_state(const FlowSolver<D>& solver);
// The solver set to state s (frozen_state's layout) with its particles at `layout`.
template <int D>
void set_frozen_state(FlowSolver<D>& solver, const std::vector<Vec<D>>& layout, const std::vector<double>& s);

}  // namespace pamg::mps::flow
