// The wall-stress torque on thin plates, on manufactured fields whose torque is known:
//  - a plate 0.3 l0 thick with a pressure that jumps across it and is linear on each side
//    (p = +-(1 + k x)): every reading of the wall pressure must return its torque, so the fits
//    neither see through the plate nor round its edges;
//  - the tank's impeller on its own particle layout (tank/impeller_parts.hpp) with p = cos 3 dphi
//    (dphi the angle ahead of the last blade: +1 on a blade's front face, -1 on its back) and a
//    rigid rotation with the impeller, u = omega x r (no viscous stress): the parts add up to
//    the whole and the viscous torque vanishes. This field varies over the blade-to-blade sector,
//    2 l0 wide at the blades' inner end at 8.5e3, so no fit of radius 3.1 l0 resolves it: the
//    readings' errors there are printed (docs/history/tank-log.md, session 14), not asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "tank/impeller_parts.hpp"
#include "tank_manufactured.hpp"
#include "tank/torque.hpp"

namespace tank = pamg::mps::tank;
using namespace tank_manufactured;
namespace pp = pamg::particles;
using V3 = Eigen::Vector3d;
using pamg::index_t;

namespace {

using Fit = pamg::mps::flow::PressureFit;
constexpr Fit kFits[] = {Fit::quadratic, Fit::linear, Fit::nearest};

}  // namespace

TEST(ImpellerParts, ThePartsCoverTheImpellerOnce) {
  tank::Scene s;
  s.particles = 3000;
  tank::TankState st;
  tank::prepare(s, st);
  const auto parts = tank::impeller_part_polygons(st.geometry);
  ASSERT_EQ(parts.size(), 6u);
  std::vector<int> seen(static_cast<std::size_t>(st.geometry.walls.size()), 0);
  for (const auto& [name, list] : parts) {
    EXPECT_FALSE(list.empty()) << name;
    for (index_t q : list) ++seen[static_cast<std::size_t>(q)];
  }
  for (index_t q : st.geometry.impeller_polygons())
    EXPECT_EQ(seen[static_cast<std::size_t>(q)], 1) << q;
  EXPECT_EQ(parts[0].second.size(), 12u);  // two faces a blade
}

TEST(ImpellerParts, APressureJumpAcrossAThinPlateGivesItsExactTorqueWithEveryReading) {
  // Plate [0.4, 0.6] x [-t/2, t/2] x [0, 0.2], t = 0.3 l0, on a jittered lattice of l0 = 0.01
  // (no particle inside). p = sign(y) (1 + k (x - 0.5)): the faces y = +-t/2 both give
  // F_y = -(1 + k (x - 0.5)) dA, so tau_z = -2 * 0.2 * integral_0.4^0.6 x (1 + k (x - 0.5)) dx;
  // the edges add |y| p terms of order t^2 (1e-5 of it).
  pp::Walls<3> walls;
  const double l0 = 0.01, t = 0.3 * l0, k = 3.0;
  const pp::Box<3> plate{pp::Vec<3>(0.4, -0.5 * t, 0.0), pp::Vec<3>(0.6, 0.5 * t, 0.2)};
  pp::add_box<3>(walls, plate, false);
  std::vector<index_t> polygons;
  for (index_t q = 0; q < walls.size(); ++q) polygons.push_back(q);
  std::vector<pp::Vec<3>> x;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.15 * l0, 0.15 * l0);
  for (double z = -0.05; z < 0.25; z += l0)
    for (double y = -0.055; y < 0.06; y += l0)  // lattice planes 0.5 l0 from the plate's mid-plane
      for (double xx = 0.35; xx < 0.65; xx += l0) {
        const V3 q(xx + jitter(rng), y + jitter(rng), z + jitter(rng));
        if (!plate.contains(q)) x.push_back(q);
      }
  std::vector<pp::Vec<3>> u(x.size(), pp::Vec<3>::Zero());
  std::vector<double> p;
  for (const auto& q : x) p.push_back((q[1] > 0.0 ? 1.0 : -1.0) * (1.0 + k * (q[0] - 0.5)));
  // integral_0.4^0.6 x dx = 0.1, integral_0.4^0.6 x (x - 0.5) dx = (0.216 - 0.064) / 3 - 0.05.
  const double exact = -2.0 * 0.2 * (0.1 + k * ((0.216 - 0.064) / 3.0 - 0.05));
  for (const Fit fit : kFits) {
    tank::TorqueOptions o;
    o.radius = 3.1 * l0;
    o.spacing = l0;
    o.viscosity = 1.0;
    o.pressure_fit = fit;
    const auto r = tank::wall_torque(walls, polygons, x, u, p, o);
    // Fits of a linear field on one side: exact up to the edges' t^2 terms. The nearest particle
    // is off by k (x_j - x_w), up to k l0 / 2, in either direction: about 1 % summed.
    const double tol = fit == Fit::nearest ? 0.02 : 1e-3;
    EXPECT_NEAR(r.pressure, exact, tol * std::abs(exact)) << "fit " << static_cast<int>(fit);
    EXPECT_EQ(r.skipped_area, 0.0);
    EXPECT_NEAR(r.viscous, 0.0, 1e-12);
  }
}

TEST(ImpellerParts, TheTanksImpellerOnItsLayoutAddsUpAndARigidRotationHasNoViscousTorque) {
  for (const long particles : {8500L}) {
    tank::Scene s;
    s.particles = particles;
    tank::TankState st;
    tank::prepare(s, st);
    manufactured(st, s.omega());
    const double exact = exact_blade_torque(st.geometry);
    ASSERT_LT(exact, 0.0);  // the front faces' +1 pushes the blades back
    for (const Fit fit : kFits) {
      tank::TorqueOptions o = tank::torque_options(s, st);
      o.pressure_fit = fit;
      const auto parts = tank::impeller_torque_parts(st, o);
      const auto whole = tank::wall_torque(st.geometry.walls, st.geometry.impeller_polygons(),
                                           st.position, st.velocity, st.pressure, o);
      double pressure = 0.0, viscous = 0.0, area = 0.0, skipped = 0.0;
      for (const auto& [name, t] : parts) {
        pressure += t.pressure;
        viscous += t.viscous;
        area += t.area;
        skipped += t.skipped_area;  // a few edge and shaft points with too few particles in front
      }
      EXPECT_EQ(parts[0].second.skipped_area, 0.0) << particles;
      EXPECT_NEAR(skipped, whole.skipped_area, 1e-12);
      const int f = static_cast<int>(fit);
      EXPECT_NEAR(pressure, whole.pressure, 1e-12 * std::abs(exact)) << particles << " fit " << f;
      EXPECT_NEAR(area, whole.area, 1e-12 * whole.area) << particles << " fit " << f;
      // Only the blade faces carry a pressure torque about the axis (the other normals are
      // radial or axial).
      EXPECT_NEAR(parts[0].second.pressure, pressure, 1e-2 * std::abs(exact))
          << particles << " fit " << f;
      EXPECT_LT(std::abs(viscous), 1e-6 * std::abs(exact)) << particles << " fit " << f;
      std::printf(
          "particles %ld fit %d: blade faces' pressure torque %.5f = %.3f of the exact %.5f\n",
          particles, f, parts[0].second.pressure, parts[0].second.pressure / exact, exact);
    }
  }
}
