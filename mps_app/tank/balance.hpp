#pragma once
// The torque balance of a finished run: in a steady state the torque the motor puts into the
// liquid through the impeller leaves it through the tank's walls and baffles, so the two
// measured torques must agree. A disagreement says which side the error is on (the flow near
// the impeller, or the torque measurement on the thin blades) without a reference value.
#include <string>
#include <utility>
#include <vector>

#include "tank/control_torque.hpp"
#include "tank/run.hpp"
#include "tank/scene.hpp"
#include "tank/torque.hpp"

namespace pamg::mps::tank {

struct TorqueBalance {
  double revolutions = 0.0;
  double impeller_drive = 0.0;  // drive torque on the impeller (N m), as torque.csv
  Torque on_tank;               // the liquid's torque on the tank, bottom, lid and baffles (body 0)
  std::vector<ControlTorque> control;  // through the control cylinders (tank/control_torque.hpp)
  // The tank's torque by part (session 11: why the tank carried 0.31 of the impeller's torque at
  // 8.5e3): "side wall", "bottom", "lid", "baffles", from the same wall fits.
  std::vector<std::pair<std::string, Torque>> parts;
  // The baffles' pressure torque with each face point's pressure from the nearest liquid particle
  // in front of it (no fit, no extrapolation to the wall): a second reading of their pressure.
  double baffles_nearest_pressure = 0.0;
};

// The tank's torque split by part (see TorqueBalance::parts).
std::vector<std::pair<std::string, Torque>> tank_torque_parts(const Scene& s, const TankState& state);
// The baffles' pressure torque from the nearest particle in front of each face point.
double baffles_nearest_pressure_torque(const Scene& s, const TankState& state);

// The liquid's torque about +z on the tank, bottom, lid and baffles (body 0) from the wall
// stresses of the state's field (the same fits as the impeller's).
Torque tank_torque(const Scene& s, const TankState& state);
// The same with other fit options (another reading of the wall pressure).
Torque tank_torque(const TankState& state, const TorqueOptions& o);

// Reads DIR/summary.json (revolutions) and DIR/liquid_final.csv of `pamg-mps tank` with scene s,
// turns the impeller to where the run ended, and measures both torques. Writes
// DIR/torque_balance.json.
TorqueBalance torque_balance(const Scene& s, const std::string& dir);

}  // namespace pamg::mps::tank
