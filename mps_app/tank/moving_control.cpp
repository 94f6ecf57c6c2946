#include "tank/moving_control.hpp"

#include <cmath>
#include <numbers>

namespace pamg::mps::tank {

std::vector<MovingControl> moving_control(const Scene& s, const TankState& st) {
  std::vector<MovingControl> out;
  const double l0 = st.spacing, mass = s.density * l0 * l0 * l0;
  for (const double R : control_radii(s)) {
    MovingControl m;
    m.stress = control_torque(s, st, R);
    // The same shell |r - R| < l0 as the stress route's, its particles sampling its volume
    // uniformly (tank/control_torque.cpp): the mean times the cylinder's area.
    double flux = 0.0, momentum = 0.0;
    long shell = 0;
    for (std::size_t i = 0; i < st.position.size(); ++i) {
      const auto& x = st.position[i];
      const double r = x.head<2>().norm();
      if (!(r > 0.0)) continue;
      const double ur = (x[0] * st.velocity[i][0] + x[1] * st.velocity[i][1]) / r;
      const double ut = (x[0] * st.velocity[i][1] - x[1] * st.velocity[i][0]) / r;
      if (r < R) momentum += mass * r * ut;
      if (std::abs(r - R) < l0) flux += s.density * r * ut * ur, ++shell;
    }
    m.convective = shell > 0 ? flux / static_cast<double>(shell) * 2.0 * std::numbers::pi * R * s.H() : 0.0;
    m.angular_momentum = momentum;
    out.push_back(m);
  }
  return out;
}

}  // namespace pamg::mps::tank
