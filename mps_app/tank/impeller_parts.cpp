#include "tank/impeller_parts.hpp"

#include <cmath>

namespace pamg::mps::tank {

namespace {

Eigen::Vector3d centroid(const pp::Walls<3>& walls, index_t q) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  const auto k = walls.polygon(q).size();
  for (std::size_t v = 0; v < k; ++v) c += walls.vertex(q, static_cast<int>(v));
  return c / static_cast<double>(k);
}

}  // namespace

std::vector<std::pair<std::string, std::vector<index_t>>> impeller_part_polygons(
    const TankGeometry& g) {
  std::vector<std::pair<std::string, std::vector<index_t>>> r = {
      {"blade faces", {}}, {"blade edges", {}}, {"disk faces", {}},
      {"disk rim", {}},    {"hub", {}},         {"shaft", {}}};
  for (const auto& part : g.parts) {
    if (part.body != g.impeller_body) continue;
    for (index_t q = part.first; q < part.last; ++q) {
      const Eigen::Vector3d n = g.walls.normal(q);
      std::size_t k = 5;
      if (part.name.rfind("blade", 0) == 0) {
        // A face's normal is tangential: across the radius through its centre, and horizontal.
        Eigen::Vector3d radial = centroid(g.walls, q);
        radial[2] = 0.0;
        const bool face = std::abs(n[2]) < 0.5 && std::abs(n.dot(radial.normalized())) < 0.5;
        k = face ? 0 : 1;
      } else if (part.name == "disk") {
        k = std::abs(n[2]) > 0.9 ? 2 : 3;
      } else if (part.name == "hub") {
        k = 4;
      }
      r[k].second.push_back(q);
    }
  }
  return r;
}

std::vector<std::pair<std::string, Torque>> impeller_torque_parts(const TankState& st,
                                                                  const TorqueOptions& o) {
  std::vector<std::pair<std::string, Torque>> r;
  for (const auto& [name, list] : impeller_part_polygons(st.geometry))
    r.emplace_back(name,
                   wall_torque(st.geometry.walls, list, st.position, st.velocity, st.pressure, o));
  return r;
}

}  // namespace pamg::mps::tank
