#pragma once
// The liquid's torque on the impeller from the wall stresses, split by part and by kind of face
// (issue 10: which part of the thin impeller the wall-stress route gets wrong). Each quadrature
// point of flow::wall_stress is fitted on its own, so the parts add up to the whole impeller's
// wall_torque exactly (up to rounding in the sums).
//   "blade faces"  the blades' two large faces (normals along the turning direction),
//   "blade edges"  the blades' tip, inner, top and bottom faces (thickness 0.02 D < l0),
//   "disk faces"   the disk's top and bottom,  "disk rim"  its side,
//   "hub", "shaft" the hub's and the shaft's faces.
#include <string>
#include <utility>
#include <vector>

#include "tank/run.hpp"
#include "tank/scene.hpp"
#include "tank/torque.hpp"

namespace pamg::mps::tank {

// The impeller's polygons sorted into the parts above, in that order (each name once, maybe empty).
std::vector<std::pair<std::string, std::vector<index_t>>> impeller_part_polygons(
    const TankGeometry& g);

// The liquid's torque on each part of the impeller, with the options o (the run's by default).
std::vector<std::pair<std::string, Torque>> impeller_torque_parts(const TankState& state,
                                                                  const TorqueOptions& o);

}  // namespace pamg::mps::tank
