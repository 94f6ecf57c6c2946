#pragma once
// The torque balance of a finished run: in a steady state the torque the motor puts into the
// liquid through the impeller leaves it through the tank's walls and baffles, so the two
// measured torques must agree. A disagreement says which side the error is on (the flow near
// the impeller, or the torque measurement on the thin blades) without a reference value.
#include <string>

#include "tank/scene.hpp"
#include "tank/torque.hpp"

namespace pamg::mps::tank {

struct TorqueBalance {
  double revolutions = 0.0;
  double impeller_drive = 0.0;  // drive torque on the impeller (N m), as torque.csv
  Torque on_tank;               // the liquid's torque on the tank, bottom, lid and baffles (body 0)
};

// Reads DIR/summary.json (revolutions) and DIR/liquid_final.csv of `pamg-mps tank` with scene s,
// turns the impeller to where the run ended, and measures both torques. Writes
// DIR/torque_balance.json.
TorqueBalance torque_balance(const Scene& s, const std::string& dir);

}  // namespace pamg::mps::tank
