// The Schaefer-Turek 2D-1 case at a small size (verify cylinder), and the 2D wall-stress
// integration it rests on, on fields whose force is known.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "flow/wall_stress.hpp"
#include "pamg/error.hpp"
#include "verify/cylinder.hpp"

namespace flow = pamg::mps::flow;
namespace pp = pamg::particles;
using V2 = pp::Vec<2>;
using pamg::index_t;

namespace {

// Particles on a jittered lattice around a 128-sided cylinder of radius r at the origin.
struct Ring {
  double r = 0.5, l0 = 0.02;
  pp::Walls<2> walls;
  std::vector<index_t> polygons;
  std::vector<V2> x;
  Ring() {
    pp::add_cylinder<2>(walls, V2(0.0, 0.0), r, 128, false);
    for (index_t q = 0; q < walls.size(); ++q) polygons.push_back(q);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> jitter(-0.15 * l0, 0.15 * l0);
    for (double y = -1.0; y < 1.0; y += l0)
      for (double xx = -1.0; xx < 1.0; xx += l0) {
        const V2 p(xx + jitter(rng), y + jitter(rng));
        if (p.norm() > r + 0.3 * l0) x.push_back(p);
      }
  }
  flow::WallStressOptions<2> options(double nu) const {
    flow::WallStressOptions<2> o;
    o.radius = 3.5 * l0;
    o.spacing = l0;
    o.density = 2.0;
    o.viscosity = nu;
    return o;
  }
};

}  // namespace

// p = k x: the force on the body is -integral of grad p over its area, -k A e_x (A of the
// polygon); a rigid translation u = const has no stress.
TEST(WallStress, LinearPressureGivesMinusGradientTimesArea2d) {
  Ring c;
  const double k = 3.0;
  std::vector<double> p;
  std::vector<V2> u(c.x.size(), V2(0.7, -0.2));
  for (const auto& xi : c.x) p.push_back(k * xi[0] + 1.0);
  const auto o = c.options(0.0);
  const auto s = flow::wall_stress<2>(c.walls, c.polygons, c.x, u, p, o);
  const double area = 0.5 * 128 * c.r * c.r * std::sin(2.0 * std::numbers::pi / 128);
  EXPECT_NEAR(s.force[0], -k * area, 1e-9 * k * area);
  EXPECT_NEAR(s.force[1], 0.0, 1e-9 * k * area);
  EXPECT_NEAR(s.area, 128 * 2.0 * c.r * std::sin(std::numbers::pi / 128), 1e-12);
  EXPECT_EQ(s.skipped_area, 0.0);
  double front = 0.0;
  ASSERT_TRUE(flow::wall_pressure<2>(c.walls, V2(-c.r, 0.0), V2(-1.0, 0.0), c.x, p, o, front));
  EXPECT_NEAR(front, 1.0 - k * c.r, 1e-9);
}

// A shear along one facet, u = s (n . (x - v0)) t (zero on the facet's line): the traction is
// mu s t, the force mu s t times the facet's length. A rigid rotation of liquid and cylinder
// together has no stress at all.
TEST(WallStress, ShearAndRotationFieldsGiveTheirExactViscousForce2d) {
  Ring c;
  std::vector<double> p(c.x.size(), 0.0);
  const index_t f = 5;
  const V2 n = c.walls.normal(f), v0 = c.walls.vertex(f, 0), t(-n[1], n[0]);
  const double rate = 1.5, mu = 2.0 * 0.5, len = (c.walls.vertex(f, 1) - v0).norm();
  std::vector<V2> shear;
  for (const auto& xi : c.x) shear.push_back(rate * n.dot(xi - v0) * t);
  const auto o = c.options(0.5);
  const std::vector<index_t> one{f};
  const auto s = flow::wall_stress<2>(c.walls, one, c.x, shear, p, o);
  EXPECT_NEAR((s.viscous_force - mu * rate * len * t).norm(), 0.0, 1e-9 * mu * rate * len);
  EXPECT_NEAR(s.pressure_force.norm(), 0.0, 1e-15);

  pp::Walls<2> turning;
  pp::RigidMotion<2> m;
  m.omega = 2.0;
  const int body = turning.add_body(m);
  pp::add_cylinder<2>(turning, V2(0.0, 0.0), c.r, 128, false, body);
  std::vector<V2> rotation;
  for (const auto& xi : c.x) rotation.emplace_back(-2.0 * xi[1], 2.0 * xi[0]);
  const auto r = flow::wall_stress<2>(turning, c.polygons, c.x, rotation, p, o);
  EXPECT_NEAR(r.viscous_force.norm() + std::abs(r.viscous_torque), 0.0, 1e-9);
  std::vector<double> short_p(3, 0.0);
  EXPECT_THROW(flow::wall_stress<2>(c.walls, c.polygons, c.x, shear, short_p, o), pamg::Error);
}

// The benchmark at 8 particles across the diameter in a channel cut to 1.0 (about 8 s on one
// thread): C_D within 20 % of 5.58 (the coarse resolution's error is 10 %: docs/verification.md),
// its step-to-step noise under 10 % (it was 15-35 % before the mirrors of a curved wall were
// complete), nothing lost through the walls, and the particle count kept by the inflow/outflow.
TEST(Cylinder, CoarseDragWithinTwentyPercentAndQuiet) {
  pamg::mps::verify::CylinderParams p;
  p.resolution = 8;
  p.length = 1.0;
  p.end_time = 1.5;
  p.average = 0.5;
  const auto r = pamg::mps::verify::run_cylinder(p);
  EXPECT_NEAR(r.cd, 5.58, 0.2 * 5.58);
  EXPECT_LT(r.cd_std, 0.1 * r.cd);
  EXPECT_LT(std::abs(r.cl), 0.2);
  EXPECT_GT(r.dp, 0.09);
  EXPECT_LT(r.dp, 0.15);
  EXPECT_EQ(r.escaped, 0);
  EXPECT_NEAR(static_cast<double>(r.particles), static_cast<double>(r.initial_particles),
              0.01 * static_cast<double>(r.initial_particles));
}

TEST(Cylinder, BadParametersAreRefused) {
  pamg::mps::verify::CylinderParams p;
  p.resolution = 2;
  EXPECT_THROW(pamg::mps::verify::run_cylinder(p), pamg::Error);
  p.resolution = 8;
  p.sides = 4;
  EXPECT_THROW(pamg::mps::verify::run_cylinder(p), pamg::Error);
  p.sides = 64;
  p.average = 10.0;
  EXPECT_THROW(pamg::mps::verify::run_cylinder(p), pamg::Error);
}
