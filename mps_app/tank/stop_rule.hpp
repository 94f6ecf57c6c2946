#pragma once
// When the frozen (quasi-static) march at one angle stops (tank/quasi_static.cpp), and why.
//
// The plain march stops when the control cylinders' drive torque changed less than
// quasi_static.tolerance (a fraction) over the last 10 steps AND the step's weighted residual
// |step(s) - s| (quasi_static.csv `residual`, over the first step's) is below
// quasi_static.residual_tolerance. The torque test alone fired at theta = 0.97 with the residual
// still 7e-2 (docs/tank.md, session 10): once the slowest mode's growth nears 1 the torque can
// change little in 10 steps while the state is far from the fixed point. The Anderson march
// (quasi_static.acceleration = "anderson") stops on the residual alone, as before: an Anderson
// iterate's torque can stand still while the state moves. Neither stops before min_steps.
#include <string>

#include "tank/scene.hpp"

namespace pamg::mps::tank {

struct StopDecision {
  bool converged = false;  // the rule is met: the angle is steady
  bool last = false;       // converged, or the last step allowed (max_steps)
  std::string reason;      // for summary.json: which test held or failed, with its numbers
};

// step n (1-based); torque_change = |drive_n - drive_{n-10}| / |drive_n| (infinite while n <= 10);
// residual = this step's weighted |step(s) - s| over the first step's.
StopDecision quasi_static_stop(const Scene& s, int n, double torque_change, double residual);

}  // namespace pamg::mps::tank
