// The tank builder: polygon count and REFERENCE.md proportions, normals into the liquid, the
// liquid fill, OBJ/VTU export, and the rotating impeller: turning it moves its mirror particles
// with it, and their no-slip velocity is the wall's, omega x r.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>

#include "temp_dir.hpp"
#include "pamg/particles/mirrors.hpp"
#include "tank/geometry.hpp"

namespace tank = pamg::mps::tank;
namespace pp = pamg::particles;
using V3 = Eigen::Vector3d;

namespace {
const tank::Part& part(const tank::TankGeometry& g, const std::string& name) {
  for (const auto& p : g.parts)
    if (p.name == name) return p;
  throw std::runtime_error("no part " + name);
}
// Bounds of a part's points in cylindrical (r) and z, and its points' extent along an axis.
struct Extent {
  double r_min = 1e300, r_max = 0, z_min = 1e300, z_max = -1e300;
};
Extent extent(const tank::TankGeometry& g, const tank::Part& p) {
  Extent e;
  for (pamg::index_t q = p.first; q < p.last; ++q)
    for (pamg::index_t i : g.walls.polygon(q)) {
      const auto& x = g.walls.points()[static_cast<std::size_t>(i)];
      e.r_min = std::min(e.r_min, std::hypot(x[0], x[1]));
      e.r_max = std::max(e.r_max, std::hypot(x[0], x[1]));
      e.z_min = std::min(e.z_min, x[2]);
      e.z_max = std::max(e.z_max, x[2]);
    }
  return e;
}
V3 centroid(const tank::TankGeometry& g, pamg::index_t q) {
  V3 c = V3::Zero();
  for (pamg::index_t i : g.walls.polygon(q)) c += g.walls.points()[static_cast<std::size_t>(i)];
  return c / static_cast<double>(g.walls.polygon(q).size());
}
}  // namespace

TEST(TankGeometry, PolygonCountOfTheStandardTank) {
  tank::TankGeometry g;
  tank::build_tank(tank::Scene{}, g);
  // 48 facets + bottom + top, 4 baffles x 3 faces, disk 24 + 2, hub 12 + 2, shaft 12, 6 blades x 6.
  EXPECT_EQ(g.walls.size(), 50 + 12 + 26 + 14 + 12 + 36);
  EXPECT_EQ(g.parts.size(), 1u + 4u + 3u + 6u);
  EXPECT_EQ(g.walls.bodies(), 2);
  EXPECT_EQ(g.impeller_polygons().size(), 26u + 14u + 12u + 36u);
  // The facet count is a parameter.
  tank::Scene s;
  s.tank_sides = 96;
  tank::TankGeometry fine;
  tank::build_tank(s, fine);
  EXPECT_EQ(fine.walls.size(), g.walls.size() + 48);
}

TEST(TankGeometry, ProportionsFollowReference) {
  const tank::Scene s;  // T = 1
  tank::TankGeometry g;
  tank::build_tank(s, g);
  const double T = 1.0, D = T / 3.0, C = T / 3.0;
  const auto t = extent(g, part(g, "tank"));
  EXPECT_NEAR(t.r_max, T / 2, 1e-12);
  EXPECT_NEAR(t.z_max - t.z_min, T, 1e-12);  // H = T
  for (int b = 0; b < 4; ++b) {
    const auto e = extent(g, part(g, "baffle " + std::to_string(b)));
    // The inner face at T/2 - T/10 (its points are off the axis plane by half the thickness).
    EXPECT_NEAR(e.r_min, std::hypot(0.4 * T, 0.005 * T), 1e-12);
    EXPECT_NEAR(e.z_max - e.z_min, T, 1e-12);
  }
  const auto disk = extent(g, part(g, "disk"));
  EXPECT_NEAR(disk.r_max, 3 * D / 8, 1e-12);  // disk diameter 3D/4
  EXPECT_NEAR(0.5 * (disk.z_min + disk.z_max), C, 1e-12);
  for (int b = 0; b < 6; ++b) {
    const auto& p = part(g, "blade " + std::to_string(b));
    const auto e = extent(g, p);
    EXPECT_NEAR(e.z_max - e.z_min, D / 5, 1e-12);               // height D/5
    EXPECT_NEAR(0.5 * (e.z_max + e.z_min), C, 1e-12);          // at the clearance
    // Radial length D/4 from D/4 to the tip at D/2 (corners are off-axis by half the thickness).
    EXPECT_NEAR(e.r_max, std::hypot(D / 2, 0.01 * D), 1e-12);
    EXPECT_NEAR(e.r_min, std::hypot(D / 4, 0.01 * D), 1e-12);
    // Blades are spaced 60 degrees.
    const V3 c = centroid(g, p.first);
    EXPECT_NEAR(std::atan2(c[1], c[0]), std::remainder(b * std::numbers::pi / 3, 2 * std::numbers::pi), 1e-9);
  }
  const auto shaft = extent(g, part(g, "shaft"));
  EXPECT_NEAR(shaft.z_max, T, 1e-12);  // up to the lid
  EXPECT_NEAR(shaft.r_max, 0.05 * D, 1e-12);
  EXPECT_NEAR(g.walls.normal(g.top_polygon)[2], -1.0, 1e-12);
}

TEST(TankGeometry, NormalsPointIntoTheLiquid) {
  tank::TankGeometry g;
  tank::build_tank(tank::Scene{}, g);
  // A point just in front of each polygon's centre is in the liquid unless another solid
  // covers it there (the shaft inside the hub, blades on the disk); just behind is never.
  int in_front = 0;
  for (pamg::index_t q = 0; q < g.walls.size(); ++q) {
    const V3 c = centroid(g, q), n = g.walls.normal(q);
    EXPECT_LT(g.clearance(c - 1e-6 * n), 0.0) << "polygon " << q << " of " << g.part_of(q).name;
    in_front += g.clearance(c + 1e-6 * n) > 0.0;
  }
  // Centres covered by design: the top and the hub's top cap (by the shaft), the disk's caps
  // (by the hub), the hub's 12 facets (by the disk), the blades' inner faces (by the disk).
  EXPECT_EQ(in_front, g.walls.size() - (1 + 1 + 2 + 12 + 6));
}

TEST(TankGeometry, LiquidFillHasTheLiquidVolume) {
  tank::TankGeometry g;
  tank::build_tank(tank::Scene{}, g);
  const double l0 = 0.02;
  const auto x = tank::fill_liquid(g, l0, 0.0);
  // Liquid volume: the 48-gon prism less the baffles, the impeller's solids (overlaps small).
  const double prism = 0.5 * 48 * 0.25 * std::sin(2 * std::numbers::pi / 48);
  const double D = 1.0 / 3.0;
  const double solids = 4 * 0.1 * 0.01 +                     // baffles (per unit height)
                        0.5 * 24 * std::pow(3 * D / 8, 2) * std::sin(2 * std::numbers::pi / 24) * 0.02 * D +
                        6 * (D / 4) * (0.02 * D) * (D / 5);   // blades, half on the disk
  const double expected = prism - solids;
  EXPECT_NEAR(static_cast<double>(x.size()) * l0 * l0 * l0, expected, 0.01 * expected);
  for (const auto& p : x) ASSERT_GE(g.clearance(p), 0.0);
}

TEST(TankGeometry, ObjAndVtuExportReadBack) {
  tank::TankGeometry g;
  tank::build_tank(tank::Scene{}, g);
  const auto dir = test_temp_dir("pamg_tank_geometry_test");
  std::filesystem::create_directories(dir);
  tank::write_obj((dir / "tank.obj").string(), g.walls);
  const auto back = pp::read_obj<3>((dir / "tank.obj").string());
  ASSERT_EQ(back.size(), g.walls.size());
  EXPECT_EQ(back.bodies(), 2);
  for (pamg::index_t q = 0; q < g.walls.size(); ++q) {
    EXPECT_NEAR((back.normal(q) - g.walls.normal(q)).norm(), 0.0, 1e-12);
    EXPECT_EQ(back.body_of_polygon(q), g.walls.body_of_polygon(q));
  }
  pp::write_walls_vtu((dir / "tank.vtu").string(), g.walls);
  std::ifstream f(dir / "tank.vtu");
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_NE(text.str().find("NumberOfCells=\"150\""), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(TankGeometry, RotatingTheImpellerMovesItsMirrorsAndGivesThemOmegaCrossR) {
  tank::Scene s;
  s.particles = 20000;
  tank::TankGeometry g;
  tank::build_tank(s, g);
  const double l0 = s.spacing(), re = s.radius * l0;
  // Liquid near the impeller only (away from the bottom, baffles and top) so that every mirror
  // is made through impeller polygons.
  std::vector<pp::Vec<3>> x;
  for (const auto& p : tank::fill_liquid(g, l0, 0.5 * l0))
    if (std::hypot(p[0], p[1]) < 0.3 && p[2] > 0.15 && p[2] < 0.55) x.push_back(p);
  ASSERT_GT(x.size(), 500u);
  pp::MirrorWalls<3> mw(g.walls, re);
  const auto before = mw.generate(x);
  ASSERT_GT(before.size(), 100u);
  const double omega = g.walls.motion(g.impeller_body).omega, dt = 0.037;  // 13.3 degrees
  g.advance(dt);
  mw.update();
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(omega * dt, V3::UnitZ()).toRotationMatrix();
  std::vector<pp::Vec<3>> turned;
  for (const auto& p : x) turned.push_back(rot * p);
  const auto after = mw.generate(turned);
  // The same mirrors, turned with the impeller.
  ASSERT_EQ(after.size(), before.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < after.size(); ++k) {
    ASSERT_EQ(after[k].source, before[k].source);
    ASSERT_EQ(after[k].kind, before[k].kind);
    ASSERT_EQ(after[k].body, g.impeller_body);
    worst = std::max(worst, (after[k].position - rot * before[k].position).norm());
  }
  EXPECT_LT(worst, 1e-12);
  // The liquid turning rigidly with the impeller: no-slip mirrors carry omega x r of their own
  // position, and the wall velocity at the wall point is omega e_z x r.
  std::vector<pp::Vec<3>> u;
  for (const auto& p : turned) u.push_back(omega * V3::UnitZ().cross(p));
  std::vector<pp::Vec<3>> um(after.size());
  pp::mirror_velocities<3>(g.walls, after, u, pp::VelocityBc::no_slip, um);
  double err = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < after.size(); ++k) {
    const V3 w = omega * V3::UnitZ().cross(after[k].position);
    err = std::max(err, (um[k] - w).norm());
    scale = std::max(scale, w.norm());
    const V3 wall = g.walls.motion(after[k].body).velocity_at(after[k].wall_point);
    EXPECT_NEAR((wall - omega * V3::UnitZ().cross(after[k].wall_point)).norm(), 0.0, 1e-12);
  }
  EXPECT_LT(err, 1e-12 * scale);
  // Tank walls stay put: a particle at the bottom gets a mirror of body 0 at rest.
  const std::vector<pp::Vec<3>> low{pp::Vec<3>(0.3, 0.0, 0.5 * l0)};
  const auto m = mw.generate(low);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.front().body, 0);
  EXPECT_NEAR(m.front().position[2], -0.5 * l0, 1e-12);
}

TEST(TankGeometry, PushOutPutsParticlesBackInTheLiquid) {
  tank::TankGeometry g;
  tank::build_tank(tank::Scene{}, g);
  g.advance(0.05);  // the impeller turned by 18 degrees: the solids' test follows it
  const double D = 1.0 / 3.0, a = 2 * std::numbers::pi * 0.05;
  // Inside blade 0 (on its turned mid-plane, beyond the disk), below the bottom, outside the wall.
  const V3 in_blade(0.45 * D * std::cos(a), 0.45 * D * std::sin(a), 1.0 / 3.0 + 0.05 * D);
  ASSERT_LT(g.clearance(in_blade), 0.0);
  for (const V3& x : {in_blade, V3(0.2, 0.1, -0.01), V3(0.6, 0.1, 0.5)}) {
    const V3 y = g.push_out(x, 0.01);
    EXPECT_GE(g.clearance(y), 0.01 - 1e-12) << x.transpose();
    EXPECT_LT((y - x).norm(), 0.2) << x.transpose();
  }
  const V3 fine(0.25, 0.25, 0.7);
  EXPECT_EQ(g.push_out(fine, 0.01), fine);
}
