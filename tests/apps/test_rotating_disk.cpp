#include "verify/rotating_disk.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Dense>

#include "pamg/error.hpp"

namespace pv = pamg::mps::verify;

namespace {
// u = f (-y, x, 0) of Jeffery's thin disk (a = 1, Omega = 1).
Eigen::Vector3d disk_velocity(const Eigen::Vector3d& x) {
  return pv::disk_rotation_factor(x.head<2>().norm(), x[2], 1.0) * Eigen::Vector3d(-x[1], x[0], 0.0);
}

// The broadside disk marched by the tank's frozen step: incremental, dt = 1.6 l0^2/nu.
pv::RotatingDiskParams broadside_at_the_tanks_step(double resolution, int steps) {
  pv::RotatingDiskParams p;
  p.broadside = true;
  p.resolution = resolution;
  p.incremental = true;
  p.dt_l0 = 1.6;
  p.steps = steps;
  return p;
}
}  // namespace

// The exact field: the disk's speed on it, the far field of a rotlet whose torque is
// 32/3 mu Omega a^3 (u = tau / (8 pi mu) e_z x x / R^3), and a vector Laplacian of zero (an
// azimuthal Stokes flow with constant pressure), by central differences.
TEST(VerifyRotatingDisk, ExactFieldIsJefferysDisk) {
  for (double r : {0.0, 0.3, 0.9}) EXPECT_NEAR(pv::disk_rotation_factor(r, 0.0, 1.0), 1.0, 1e-12) << r;
  EXPECT_NEAR(pv::disk_spheroidal_lambda(2.0, 0.0, 1.0), std::sqrt(3.0), 1e-12);
  const double R = 60.0;
  const double rotlet = (32.0 / 3.0) / (8.0 * std::numbers::pi);  // tau / (8 pi mu) for mu = 1
  EXPECT_NEAR(pv::disk_rotation_factor(R, 0.0, 1.0) * R * R * R / rotlet, 1.0, 1e-3);
  EXPECT_NEAR(pv::disk_rotation_factor(0.6 * R, 0.8 * R, 1.0) * R * R * R / rotlet, 1.0, 1e-3);
  const double h = 1e-3;
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.5, 0.2, 0.3), Eigen::Vector3d(1.2, -0.4, 0.1),
                                  Eigen::Vector3d(0.3, 0.9, -0.7)}) {
    Eigen::Vector3d lap = -6.0 * disk_velocity(x);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[k] = h;
      lap += disk_velocity(x + e) + disk_velocity(x - e);
    }
    EXPECT_LT((lap / (h * h)).norm(), 1e-3) << x.transpose();
  }
  EXPECT_NEAR(pv::sphere_rotation_factor(0.0, 2.0, 1.0), 0.125, 1e-15);
}

// The broadside disk's field (x = 0 plane, turning about z; mu = 2): the disk's normal velocity
// -Omega y on it, zero in-plane velocity there; a force dipole (1/R^2) far away (a stresslet as
// well as the rotlet: a disk turned about a diameter strains the liquid); Stokes's equations mu lap u = grad p, div u = 0 by
// central differences; the faces' pressure +/- C y / (2 sqrt(a^2 - rho^2)), C = 16 mu Omega / pi,
// whose jump integrates to the same torque, all of it pressure.
TEST(VerifyRotatingDisk, BroadsideFieldSolvesStokesWithTheDisksTorque) {
  const double mu = 2.0, C = 16.0 * mu / std::numbers::pi;
  auto U = [&](const Eigen::Vector3d& x) { return pv::broadside_disk_field(x, 1.0, 1.0, mu).u; };
  auto P = [&](const Eigen::Vector3d& x) { return pv::broadside_disk_field(x, 1.0, 1.0, mu).p; };
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.02, 0.5, 0.3), Eigen::Vector3d(-0.02, -0.2, 0.7)}) {
    const Eigen::Vector3d u = U(x);
    EXPECT_NEAR(u[0], -x[1], 0.03) << x.transpose();
    EXPECT_NEAR(u[1], 0.0, 0.03);
    EXPECT_NEAR(u[2], 0.0, 0.03);
    const double rho2 = x[1] * x[1] + x[2] * x[2], face = C * x[1] / (2.0 * std::sqrt(1.0 - rho2));
    EXPECT_NEAR(P(x), x[0] > 0 ? -face : face, 0.05 * std::abs(face)) << x.transpose();
  }
  // The torque: the faces' pressure jump integrated over the disk (rho = sin t, so the rim's
  // 1/sqrt singularity cancels), against 32/3 mu Omega a^3; and a force dipole far away (1/R^2).
  double torque = 0.0;
  const int n = 48;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double t = 0.5 * std::numbers::pi * (i + 0.5) / n, phi = 2.0 * std::numbers::pi * (j + 0.5) / n;
      const double rho = std::sin(t), y = rho * std::cos(phi), z = rho * std::sin(phi);
      const double jump = P(Eigen::Vector3d(-1e-5, y, z)) - P(Eigen::Vector3d(1e-5, y, z));
      torque += y * jump * rho * std::cos(t) * (0.5 * std::numbers::pi / n) * (2.0 * std::numbers::pi / n);
    }
  EXPECT_NEAR(torque / ((32.0 / 3.0) * mu), 1.0, 1e-2);
  for (const Eigen::Vector3d& e : {Eigen::Vector3d(0.6, 0.8, 0.0), Eigen::Vector3d(0.0, 0.6, 0.8)}) {
    const double u1 = U(30.0 * e).norm() * 900.0, u2 = U(60.0 * e).norm() * 3600.0;
    EXPECT_NEAR(u2 / u1, 1.0, 0.01) << e.transpose();
    EXPECT_GT(u2, 0.01);
  }
  const double h = 1e-2;
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.5, 0.2, 0.3), Eigen::Vector3d(0.3, 1.2, -0.4),
                                  Eigen::Vector3d(-0.7, 0.3, 0.9)}) {
    Eigen::Vector3d lap = -6.0 * U(x), gp;
    double div = 0.0;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[k] = h;
      lap += U(x + e) + U(x - e);
      gp[k] = (P(x + e) - P(x - e)) / (2 * h);
      div += (U(x + e)[k] - U(x - e)[k]) / (2 * h);
    }
    EXPECT_LT((mu * lap / (h * h) - gp).norm(), 2e-3 * gp.norm() + 1e-6) << x.transpose();
    EXPECT_LT(std::abs(div), 1e-3) << x.transpose();
  }
}

// A thin disk (0.15 l0 thick, a = 4 l0) in the exact field prescribed beyond 2a: the discrete
// steady state's torque is the exact one and nothing turns faster than the disk. Before the
// mirror rule for sharp corners (particles/src/mirrors.cpp, filter_visible) the liquid under
// the disk saw its rim's corner mirrors: torque 0.56 of the exact, liquid at 1.32 Omega r.
TEST(VerifyRotatingDisk, ThinDiskTorqueAndFieldMatchStokes) {
  pv::RotatingDiskParams p;
  p.resolution = 4.0;
  p.outer = 2.0;
  p.steps = 3;
  p.dt = 1.0;
  const auto r = pv::run_rotating_disk(p);
  EXPECT_NEAR(r.torque_flow / r.torque_exact, 1.0, 0.07);
  EXPECT_LT(r.max_ratio, 1.0);
  EXPECT_LT(r.field_error, 0.03);
  EXPECT_LT(r.max_change, 2e-3);  // steady
  EXPECT_GT(r.bands[0].count, 0);
  EXPECT_EQ(r.inside, 0);
}

// The disk turned broadside (its faces push the liquid; the torque is all pressure). The plain
// projection's steady state, with dp/dn = 0 at the faces, carries about half the exact torque
// through a sphere round the disk (0.44-0.50 at a/l0 = 3-6, docs/tank.md), and the wall fit
// reads it as viscous; the incremental pressure correction carries most of it after a few
// steps. The sphere route on the exact field checks the route itself.
TEST(VerifyRotatingDisk, BroadsidePressureNeedsTheIncrementalCorrection) {
  pv::RotatingDiskParams p;
  p.broadside = true;
  p.resolution = 2.5;
  p.outer = 2.5;
  p.dt = 0.18;
  p.steps = 8;
  const auto plain = pv::run_rotating_disk(p);
  p.incremental = true;
  const auto inc = pv::run_rotating_disk(p);
  EXPECT_NEAR(plain.torque_shells_exact[1] / plain.torque_exact, 1.0, 0.05);
  EXPECT_LT(plain.torque_shells[1] / plain.torque_exact, 0.6);
  EXPECT_LT(plain.torque_flow_pressure / plain.torque_exact, 0.3);
  EXPECT_GT(inc.torque_shells[1] / inc.torque_exact, 0.65);
  EXPECT_GT(inc.torque_flow_pressure / inc.torque_exact, 0.4);
  EXPECT_EQ(inc.inside, 0);
  std::printf("broadside a/l0 2.5: sphere torque / exact: plain %.3f, incremental %.3f (exact field %.3f); "
              "pressure part %.3f, %.3f\n", plain.torque_shells[1] / plain.torque_exact,
              inc.torque_shells[1] / inc.torque_exact, plain.torque_shells_exact[1] / plain.torque_exact,
              plain.torque_flow_pressure / plain.torque_exact, inc.torque_flow_pressure / inc.torque_exact);
}

TEST(VerifyRotatingDisk, BadParametersAreRefused) {
  pv::RotatingDiskParams p;
  p.reynolds = 2.0;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p = {};
  p.outer = 1.0;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p = {};
  p.thickness = 0.0;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p = {};
  p.broadside = true;
  p.moving = true;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  // Session 11: the kept pressure fraction and the stabilisations are the incremental step's.
  p = {};
  p.pressure_keep = 0.9;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p.incremental = true;
  p.pressure_keep = 1.5;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p = {};
  p.stabilisation = 0.1;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p.incremental = true;
  p.stabilisation = -0.1;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
}

// Session 11 (docs/tank.md): with the tank's step (dt = 1.6 l0^2/nu) the kept fraction theta < 1
// converges on the broadside disk but carries less of the torque through the sphere than theta = 1
// (a/l0 = 3: 0.73 at theta 0.9, 0.55 at 0.5, against 1.00), the deficit growing with 1 - theta.
// Here a/l0 = 2.5 and 15 steps from the exact field (30 steps: 0.65 and 0.50 of the route on the
// exact field).
TEST(VerifyRotatingDisk, BroadsideKeptPressureFractionLosesTorqueAtTheWall) {
  pv::RotatingDiskParams p = broadside_at_the_tanks_step(2.5, 15);
  double shell[2];
  for (int k = 0; k < 2; ++k) {
    p.pressure_keep = k == 0 ? 0.9 : 0.5;
    const auto r = pv::run_rotating_disk(p);
    shell[k] = r.torque_shells[1] / r.torque_shells_exact[1];
    std::printf("broadside a/l0 2.5, theta %.1f: through R = 2a / the same on the exact field %.3f, growth %.3f, "
                "last change %.2e\n", p.pressure_keep, shell[k], r.growth, r.max_change);
    EXPECT_LT(r.growth, 0.95);
  }
  EXPECT_LT(shell[0], 0.9);
  EXPECT_LT(shell[1], shell[0] - 0.1);
}

// Session 12 (docs/tank.md): the frozen march as a fixed-point solve. A stabilised step (theta < 1)
// has no eigenvalue at or above 1, so Anderson acceleration converges where the plain march
// creeps (theta = 0.97: growth ~0.94), and a continuation (5 steps at theta = 0.9, then 0.97)
// reaches the same fixed point as the direct solve. (That the accelerated limit is the plain
// march's fixed point: Anderson.AcceleratedStabilisedStepOnTheStirredBox, and the tank at theta
// 0.9, 50.26 either way.)
TEST(VerifyRotatingDisk, AndersonConvergesTheWeaklyStabilisedBroadsideMarch) {
  pv::RotatingDiskParams p = broadside_at_the_tanks_step(2.0, 30);
  p.pressure_keep = 0.97;
  p.anderson_depth = 20;
  p.residual_tolerance = 1e-5;
  const auto fast = pv::run_rotating_disk(p);
  p.anderson_depth = 0;
  const auto plain = pv::run_rotating_disk(p);
  p.anderson_depth = 20;
  p.start_steps = 5;
  p.start_pressure_keep = 0.9;
  const auto cont = pv::run_rotating_disk(p);
  std::printf("broadside a/l0 2, theta 0.97, 30 steps: Anderson residual %.2e in %d steps (R = 2a %.4f), plain "
              "%.2e (%.4f, growth %.3f); continuation from 0.9: %.2e in %d steps (%.4f)\n",
              fast.residual, fast.steps, fast.torque_shells[1] / fast.torque_exact, plain.residual,
              plain.torque_shells[1] / plain.torque_exact, plain.growth, cont.residual, cont.steps,
              cont.torque_shells[1] / cont.torque_exact);
  EXPECT_TRUE(fast.converged);
  EXPECT_FALSE(plain.converged);
  EXPECT_GT(plain.residual, 100 * fast.residual);
  EXPECT_GT(plain.growth, 0.9);
  EXPECT_TRUE(cont.converged);
  EXPECT_NEAR(cont.torque_shells[1], fast.torque_shells[1], 1e-3 * fast.torque_exact);
  ASSERT_EQ(cont.history.size(), static_cast<std::size_t>(cont.steps));
  EXPECT_EQ(cont.history[4].pressure_keep, 0.9);
  EXPECT_EQ(cont.history[5].pressure_keep, 0.97);
}

TEST(VerifyRotatingDisk, BadFixedPointParametersAreRefused) {
  pv::RotatingDiskParams p;
  p.broadside = true;
  p.anderson_depth = 20;  // without --incremental
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p.incremental = true;
  p.anderson_depth = 300;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p.anderson_depth = 0;
  p.residual_tolerance = 1.5;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p.residual_tolerance = 0.0;
  p.start_steps = 3;  // without a start value
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p.start_pressure_keep = 0.9;
  p.start_steps = p.steps;  // not below --steps
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p.start_steps = 0;  // a start value without start steps
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
  p.start_steps = 2;
  p.start_pressure_keep = 1.5;
  EXPECT_THROW(pv::run_rotating_disk(p), pamg::Error);
}
