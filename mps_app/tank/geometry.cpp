#include "tank/geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>

#include "pamg/error.hpp"

namespace pamg::mps::tank {

double ConvexSolid::signed_distance(const Eigen::Vector3d& x) const {
  double d = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < normal.size(); ++k) d = std::max(d, normal[k].dot(x) - offset[k]);
  return d;
}

namespace {

using V3 = Eigen::Vector3d;

// A box in a frame turned by `angle` about z: local x in [x0, x1] (radial), y in [-w/2, w/2]
// (tangential), z in [z0, z1]. Adds its faces (outward normals = into the liquid) except
// those `skip` names ("x0", "x1", "y0", "y1", "z0", "z1") and returns the solid.
ConvexSolid add_turned_box(pp::Walls<3>& walls, int body, const std::string& name, double angle, double x0,
                           double x1, double w, double z0, double z1, const std::vector<std::string>& skip) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, V3::UnitZ()).toRotationMatrix();
  auto corner = [&](int i, int j, int k) { return V3(r * V3(i ? x1 : x0, j ? 0.5 * w : -0.5 * w, k ? z1 : z0)); };
  ConvexSolid s;
  s.name = name;
  s.body = body;
  auto face = [&](const char* id, std::vector<V3> v, const V3& local_normal, double local_offset) {
    s.normal.push_back(r * local_normal);
    s.offset.push_back(local_offset);  // a rotation about the origin keeps n . x
    if (std::find(skip.begin(), skip.end(), id) != skip.end()) return;
    walls.add_polygon(std::vector<pp::Vec<3>>(v.begin(), v.end()), body, name + " face " + id);
  };
  // Counter-clockwise seen from outside (the liquid).
  face("z0", {corner(0, 0, 0), corner(0, 1, 0), corner(1, 1, 0), corner(1, 0, 0)}, -V3::UnitZ(), -z0);
  face("z1", {corner(0, 0, 1), corner(1, 0, 1), corner(1, 1, 1), corner(0, 1, 1)}, V3::UnitZ(), z1);
  face("y0", {corner(0, 0, 0), corner(1, 0, 0), corner(1, 0, 1), corner(0, 0, 1)}, -V3::UnitY(), 0.5 * w);
  face("y1", {corner(0, 1, 0), corner(0, 1, 1), corner(1, 1, 1), corner(1, 1, 0)}, V3::UnitY(), 0.5 * w);
  face("x0", {corner(0, 0, 0), corner(0, 0, 1), corner(0, 1, 1), corner(0, 1, 0)}, -V3::UnitX(), -x0);
  face("x1", {corner(1, 0, 0), corner(1, 1, 0), corner(1, 1, 1), corner(1, 0, 1)}, V3::UnitX(), x1);
  return s;
}

// A prism about the z axis (vertices on the circle of radius r) from z0 to z1, fluid outside.
ConvexSolid add_prism(pp::Walls<3>& walls, int body, const std::string& name, double r, int sides, double z0,
                      double z1, bool caps) {
  pp::add_cylinder<3>(walls, pp::Vec<3>::Zero(), r, sides, false, body, z0, z1, caps);
  ConvexSolid s;
  s.name = name;
  s.body = body;
  const double apothem = r * std::cos(std::numbers::pi / sides);
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / sides;  // facet k's mid-angle
    s.normal.emplace_back(std::cos(a), std::sin(a), 0.0);
    s.offset.push_back(apothem);
  }
  s.normal.push_back(-V3::UnitZ());
  s.offset.push_back(-z0);
  s.normal.push_back(V3::UnitZ());
  s.offset.push_back(z1);
  return s;
}

}  // namespace

void build_tank(const Scene& s, TankGeometry& g) {
  if (!g.walls.empty()) throw Error("tank: build_tank needs a fresh geometry");
  s.validate();
  const double T = s.T(), D = s.D(), H = s.H(), R = 0.5 * T, c = s.clearance * T;
  g.tank_radius = R;
  g.height = H;
  auto part = [&](const std::string& name, int body, auto&& add) {
    Part p{name, g.walls.size(), 0, body};
    add();
    p.last = g.walls.size();
    g.parts.push_back(p);
  };
  // Tank: side facets, bottom (n = +z), top (n = -z) — the last polygon.
  part("tank", 0, [&] { pp::add_cylinder<3>(g.walls, pp::Vec<3>::Zero(), R, s.tank_sides, true, 0, 0.0, H, true); });
  g.top_polygon = g.walls.size() - 1;
  // Baffles against the wall, centred on a facet vertex when tank_sides is a multiple of
  // baffles; each reaches out to the vertices' circle so that it meets the facets with no gap.
  for (int b = 0; b < s.baffles; ++b) {
    const double a = 2.0 * std::numbers::pi * b / s.baffles;
    part("baffle " + std::to_string(b), 0, [&] {
      g.solids.push_back(add_turned_box(g.walls, 0, "baffle " + std::to_string(b), a, R - s.baffle_width * T, R,
                                        s.baffle_thickness * T, 0.0, H, {"x1", "z0", "z1"}));
    });
  }
  pp::RigidMotion<3> spin;
  spin.omega = s.omega();
  spin.axis = V3::UnitZ();
  g.impeller_body = g.walls.add_body(spin);
  const int imp = g.impeller_body;
  const double rd = 0.5 * s.disk_diameter * D, td = s.disk_thickness * D;
  part("disk", imp, [&] { g.solids.push_back(add_prism(g.walls, imp, "disk", rd, s.disk_sides, c - 0.5 * td, c + 0.5 * td, true)); });
  const double hh = s.hub_height * D;
  part("hub", imp, [&] {
    g.solids.push_back(add_prism(g.walls, imp, "hub", 0.5 * s.hub_diameter * D, s.hub_sides, c - 0.5 * hh, c + 0.5 * hh, true));
  });
  part("shaft", imp, [&] {
    g.solids.push_back(add_prism(g.walls, imp, "shaft", 0.5 * s.shaft_diameter * D, s.shaft_sides, c, H, false));
  });
  const double L = s.blade_length * D, hb = s.blade_height * D;
  for (int b = 0; b < s.blades; ++b) {
    // Blades centred on the disk's rim (half on the disk, half beyond it): each is its own
    // convex solid, overlapping the disk.
    const double a = 2.0 * std::numbers::pi * b / s.blades;
    part("blade " + std::to_string(b), imp, [&] {
      g.solids.push_back(add_turned_box(g.walls, imp, "blade " + std::to_string(b), a, rd - 0.5 * L, rd + 0.5 * L,
                                        s.blade_thickness * D, c - 0.5 * hb, c + 0.5 * hb, {}));
    });
  }
}

std::vector<index_t> TankGeometry::impeller_polygons() const {
  std::vector<index_t> p;
  for (index_t q = 0; q < walls.size(); ++q)
    if (walls.body_of_polygon(q) == impeller_body) p.push_back(q);
  return p;
}

void TankGeometry::advance(double dt) {
  impeller_angle += walls.motion(impeller_body).omega * dt;
  walls.advance(dt);
}

double TankGeometry::clearance(const Eigen::Vector3d& x) const {
  V3 ignored;
  return clearance(x, ignored);
}

double TankGeometry::clearance(const Eigen::Vector3d& x, Eigen::Vector3d& dir) const {
  // Tank: inside the prism of the facets, above the bottom, below the top.
  const auto& tank = parts.front();
  double d = x[2];
  dir = V3::UnitZ();
  if (height - x[2] < d) d = height - x[2], dir = -V3::UnitZ();
  for (index_t p = tank.first; p < tank.last; ++p) {
    const double dp = walls.normal(p).dot(x - walls.vertex(p, 0));
    if (dp < d) d = dp, dir = walls.normal(p);
  }
  const Eigen::Matrix3d back = Eigen::AngleAxisd(-impeller_angle, V3::UnitZ()).toRotationMatrix();
  const V3 xi = back * x;  // x in the impeller's frame at angle 0
  for (const auto& s : solids) {
    const bool turning = s.body == impeller_body;
    const V3& xs = turning ? xi : x;
    // The solid's limiting face: the one x is furthest in front of.
    std::size_t best = 0;
    double ds = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < s.normal.size(); ++k) {
      const double dk = s.normal[k].dot(xs) - s.offset[k];
      if (dk > ds) ds = dk, best = k;
    }
    if (ds < d) d = ds, dir = turning ? V3(back.transpose() * s.normal[best]) : s.normal[best];
  }
  return d;
}

Eigen::Vector3d TankGeometry::push_out(const Eigen::Vector3d& x, double min) const {
  V3 y = x, dir;
  for (int pass = 0; pass < 4; ++pass) {
    const double d = clearance(y, dir);
    if (d >= min) break;
    y += (min - d) * dir;
  }
  return y;
}

const Part& TankGeometry::part_of(index_t polygon) const {
  for (const auto& p : parts)
    if (polygon >= p.first && polygon < p.last) return p;
  throw Error("tank: polygon " + std::to_string(polygon) + " belongs to no part");
}

std::vector<pp::Vec<3>> fill_liquid(const TankGeometry& g, double l0, double min_clearance, double offset) {
  if (!(l0 > 0.0)) throw Error("tank: fill_liquid needs a positive spacing");
  std::vector<pp::Vec<3>> x;
  const int nr = static_cast<int>(std::ceil(g.tank_radius / l0)) + 1;
  const int nz = static_cast<int>(std::floor(g.height / l0));
  for (int k = 0; k < nz; ++k)
    for (int j = -nr; j < nr; ++j)
      for (int i = -nr; i < nr; ++i) {
        const pp::Vec<3> p((i + offset) * l0, (j + offset) * l0, (k + 0.5) * l0);
        if (std::hypot(p[0], p[1]) > g.tank_radius) continue;
        if (g.clearance(p) >= min_clearance) x.push_back(p);
      }
  return x;
}

void write_obj(const std::string& path, const pp::Walls<3>& walls) {
  std::ofstream f(path);
  if (!f) throw Error("tank: cannot open '" + path + "' for writing");
  f.precision(17);
  f << "# stirred tank: body 0 = tank and baffles, body 1 = impeller; normals into the liquid\n";
  std::vector<long> obj_index(walls.points().size(), 0);
  long next = 1;
  for (int b = 0; b < walls.bodies(); ++b) {
    f << "o " << (b == 0 ? "tank" : "body" + std::to_string(b)) << "\n";
    for (std::size_t i = 0; i < walls.points().size(); ++i) {
      if (walls.body_of_point(static_cast<index_t>(i)) != b) continue;
      const auto& x = walls.points()[i];
      f << "v " << x[0] << ' ' << x[1] << ' ' << x[2] << "\n";
      obj_index[i] = next++;
    }
    for (index_t p = 0; p < walls.size(); ++p) {
      if (walls.body_of_polygon(p) != b) continue;
      f << "f";
      for (index_t i : walls.polygon(p)) f << ' ' << obj_index[static_cast<std::size_t>(i)];
      f << "\n";
    }
  }
  f.close();
  if (!f) throw Error("tank: writing '" + path + "' failed");
}

}  // namespace pamg::mps::tank
