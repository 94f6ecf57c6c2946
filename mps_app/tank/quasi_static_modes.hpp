#pragma once
// Where the frozen march's slowest modes sit in the tank (quasi_static.modes > 0; docs/tank.md,
// session 13): after an angle's march, Arnoldi on the step's linear part (flow/frozen_modes.hpp)
// from the march's last change, and per Ritz pair its share in the pressure and within 1, 2, 3 l0
// (and the operators' radius) of the impeller's polygons and of any wall. Writes
// modes_angle_KK.csv (one row a Ritz pair, largest |lambda| first) and mode_top_angle_KK.csv (the
// largest pair's 500 particles of largest share: x, y, z, share, pressure share, distances in l0).
#include <string>
#include <vector>

#include "flow/frozen_modes.hpp"
#include "tank/run.hpp"

namespace pamg::mps::tank {

// start: the march's last change (u then p per particle, unweighted); weight: the march's.
// Returns the largest |lambda| found.
double write_quasi_static_modes(const Scene& s, const TankState& st, flow::FlowSolver<3>& solver,
                                const std::vector<pp::Vec<3>>& layout, const std::vector<double>& weight,
                                const std::vector<double>& start, int angle_index, const std::string& out,
                                bool progress);

}  // namespace pamg::mps::tank
