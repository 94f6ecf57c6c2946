#include "flow/keep_rows.hpp"

#include <algorithm>
#include <string>

#include "pamg/error.hpp"

namespace pamg::mps::flow {

namespace pp = pamg::particles;

std::string_view to_string(KeepRows k) {
  switch (k) {
    case KeepRows::all: return "all";
    case KeepRows::moving_walls: return "moving_walls";
    case KeepRows::walls: return "walls";
  }
  return "all";
}

KeepRows keep_rows_from(std::string_view name, std::string_view what) {
  for (auto k : {KeepRows::all, KeepRows::moving_walls, KeepRows::walls})
    if (name == to_string(k)) return k;
  throw Error(std::string(what) + " = '" + std::string(name) + "' is not one of all, moving_walls, walls");
}

template <int D>
std::vector<double> wall_distance(const pp::Walls<D>& walls, const std::vector<pp::Mirror<D>>& mirrors,
                                  const std::vector<pp::Vec<D>>& x, bool only_moving) {
  std::vector<double> d(x.size(), std::numeric_limits<double>::infinity());
  for (const auto& m : mirrors) {
    if (m.kind == pp::MirrorKind::face_face) continue;  // its midpoint is not on a wall
    const auto& motion = walls.motion(m.body);
    if (only_moving && motion.omega == 0.0 && motion.velocity.squaredNorm() == 0.0) continue;
    const auto s = static_cast<std::size_t>(m.source);
    d[s] = std::min(d[s], (x[s] - m.wall_point).norm());
  }
  return d;
}

template <int D>
std::vector<double> pressure_keep_field(const pp::Walls<D>& walls, const std::vector<pp::Mirror<D>>& mirrors,
                                        const std::vector<pp::Vec<D>>& x, KeepRows rows, double theta,
                                        double distance) {
  if (rows == KeepRows::all) return {};
  const auto d = wall_distance<D>(walls, mirrors, x, rows == KeepRows::moving_walls);
  std::vector<double> keep(x.size(), 1.0);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (d[i] < std::numeric_limits<double>::infinity() && (distance <= 0.0 || d[i] <= distance)) keep[i] = theta;
  return keep;
}

template std::vector<double> wall_distance<2>(const pp::Walls<2>&, const std::vector<pp::Mirror<2>>&,
                                              const std::vector<pp::Vec<2>>&, bool);
template std::vector<double> wall_distance<3>(const pp::Walls<3>&, const std::vector<pp::Mirror<3>>&,
                                              const std::vector<pp::Vec<3>>&, bool);
template std::vector<double> pressure_keep_field<2>(const pp::Walls<2>&, const std::vector<pp::Mirror<2>>&,
                                                    const std::vector<pp::Vec<2>>&, KeepRows, double, double);
template std::vector<double> pressure_keep_field<3>(const pp::Walls<3>&, const std::vector<pp::Mirror<3>>&,
                                                    const std::vector<pp::Vec<3>>&, KeepRows, double, double);

}  // namespace pamg::mps::flow
