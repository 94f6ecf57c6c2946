#pragma once
// Manufactured fields on the tank's own layout (tests of the impeller's torque routes):
// p = cos 3 dphi (dphi the angle ahead of the last blade: +1 on a blade's front face, -1 on its
// back) with its exact pressure torque on the blade faces, and a rigid rotation u = omega x r.
#include <cmath>
#include <numbers>

#include "tank/impeller_parts.hpp"

namespace tank_manufactured {

using V3 = Eigen::Vector3d;
namespace tank = pamg::mps::tank;
using pamg::index_t;

constexpr double kPi = std::numbers::pi;

// cos(3 dphi), dphi in [0, 2 pi / 6): the angle ahead of the last blade (blades at k 60 deg).
inline double jump_field(const V3& x) {
  const double sector = 2.0 * kPi / 6.0;
  double a = std::fmod(std::atan2(x[1], x[0]), sector);
  if (a < 0.0) a += sector;
  return std::cos(3.0 * a);
}

// The exact pressure torque about +z of jump_field on the blade faces: a fine bilinear grid on
// each (quadrilateral) face, the wetted points only (the disk cuts through the blades).
inline double exact_blade_torque(const tank::TankGeometry& g) {
  double torque = 0.0;
  const auto parts = tank::impeller_part_polygons(g);  // kept: a range-for over [0] would dangle
  for (index_t q : parts[0].second) {
    const V3 n = g.walls.normal(q), v0 = g.walls.vertex(q, 0), v1 = g.walls.vertex(q, 1),
             v2 = g.walls.vertex(q, 2), v3 = g.walls.vertex(q, 3);
    const int m = 400;
    const double da = 0.5 * ((v2 - v0).cross(v3 - v1)).norm() / (m * m);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {
        const double s = (a + 0.5) / m, t = (b + 0.5) / m;
        const V3 x = (1 - s) * (1 - t) * v0 + s * (1 - t) * v1 + s * t * v2 + (1 - s) * t * v3;
        const V3 front = x + 1e-9 * n;
        if (g.clearance(front) <= 0.0) continue;
        torque += x.cross(-jump_field(front) * n * da)[2];
      }
  }
  return torque;
}

inline void manufactured(tank::TankState& st, double omega) {
  st.velocity.resize(st.position.size());
  st.pressure.resize(st.position.size());
  for (std::size_t i = 0; i < st.position.size(); ++i) {
    st.velocity[i] = omega * V3::UnitZ().cross(st.position[i]);
    st.pressure[i] = jump_field(st.position[i]);
  }
}

}  // namespace tank_manufactured
