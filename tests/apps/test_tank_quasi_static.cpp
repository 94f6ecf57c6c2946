// The tank's frozen-rotor evaluation (tank/quasi_static.hpp): the frozen step keeps the layout,
// the control-cylinder torque (tank/control_torque.hpp) is exact on a field with a known
// torque, and a tiny run writes the moving run's columns and keys with a positive torque.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "temp_dir.hpp"
#include "flow/frozen.hpp"
#include "pamg/error.hpp"
#include "tank/control_torque.hpp"
#include "tank/quasi_static.hpp"
#include "tank/stop_rule.hpp"

namespace tank = pamg::mps::tank;

// A line vortex u = A/r e_theta (p = 0) is a Stokes flow with sigma_{r theta} = -2 mu A / r^2:
// the liquid inside r = R takes 4 pi mu A H through the cylinder whatever R. The bottom and lid
// do not see it as no-slip (u != 0 there), so only the cylinder's part is checked.
TEST(TankQuasiStatic, ControlCylinderCarriesTheLineVortexsTorque) {
  tank::Scene s;
  s.particles = 20000;
  tank::TankState st;
  tank::prepare(s, st);
  const double A = 0.05, mu = s.density * s.kinematic_viscosity();
  for (std::size_t i = 0; i < st.position.size(); ++i) {
    const auto& x = st.position[i];
    const double r2 = x.head<2>().squaredNorm();
    st.velocity[i] = A / r2 * Eigen::Vector3d(-x[1], x[0], 0.0);
  }
  const double exact = 4.0 * std::numbers::pi * mu * A * s.H();
  const auto radii = tank::control_radii(s);
  ASSERT_EQ(radii.size(), 2u);
  for (double R : radii) {
    const auto c = tank::control_torque(s, st, R);
    EXPECT_GT(c.shell_particles, 100);
    EXPECT_NEAR(c.through / exact, 1.0, 0.03) << "R = " << R << ", shell " << c.shell_particles << " of " << 2 * std::numbers::pi * R * 2 * st.spacing * s.H() / std::pow(st.spacing, 3);
  }
  EXPECT_THROW(tank::control_torque(s, st, 0.1), pamg::Error);  // inside the blade tips
  EXPECT_THROW(tank::control_torque(s, st, 0.45), pamg::Error);  // in the baffles
}

TEST(TankQuasiStatic, FrozenStepPutsTheParticlesBack) {
  tank::Scene s;
  s.particles = 3000;
  tank::TankState st;
  tank::prepare(s, st, 0.1);
  auto fp = tank::flow_params(s, st);
  fp.incremental = true;
  fp.shifting = 0.0;
  fp.density_relaxation = 0.0;
  pamg::mps::flow::FlowSolver<3> solver(st.geometry.walls, fp, st.position, st.velocity);
  solver.set_pressure_outlet(tank::pressure_reference(st.position));
  const auto layout = st.position;
  const auto r = pamg::mps::flow::frozen_step<3>(solver, layout);
  EXPECT_EQ(solver.positions(), layout);
  EXPECT_GT(r.max_change, 0.0);  // the impeller set the liquid moving
  EXPECT_GT(r.step.ppe_iterations, 0);
  EXPECT_THROW(pamg::mps::flow::frozen_step<3>(solver, std::vector<Eigen::Vector3d>(3)), pamg::Error);
}

// A tiny frozen-rotor scene: particles, angles and the steps allowed per angle.
tank::Scene tiny_quasi_static(long particles, int angles, int min_steps, int max_steps) {
  tank::Scene s;
  s.particles = particles;
  s.mode = "quasi_static";
  s.qs_angles = angles;
  s.qs_min_steps = min_steps;
  s.qs_max_steps = max_steps;
  return s;
}

TEST(TankQuasiStatic, TinyRunWritesTheRunsColumnsAndKeys) {
  const tank::Scene s = tiny_quasi_static(3000, 2, 1, 3);
  const auto dir = test_temp_dir("pamg_tank_quasi_static_test");
  std::filesystem::remove_all(dir);
  tank::run(s, {dir.string(), false, false});
  std::ifstream csv(dir / "torque.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,revolutions,torque,pressure,viscous,Np");
  long rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 2);  // one per angle
  const auto j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  for (const char* key : {"particles", "polygons", "reynolds", "power_number", "np_re", "revolutions", "seconds",
                          "seconds_per_step", "pressure_iterations", "pressure_share", "viscous_iterations",
                          "viscous_share", "tank_over_impeller", "np_re_control", "pressure_anchor", "pressure_force"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["mode"], "quasi_static");
  EXPECT_EQ(j["pressure_anchor"], "particle");  // the default: the step as before
  EXPECT_EQ(j["pressure_force"], "lsmps");       // the default: the step as before
  EXPECT_EQ(j["steps"], 6);
  EXPECT_GT(j["torque"].get<double>(), 0.0);  // the liquid resists the impeller
  EXPECT_TRUE(std::isfinite(j["np_re"].get<double>()));
  // The second angle is half the 30 degree period on.
  EXPECT_NEAR(j["revolutions"].get<double>(), 15.0 / 360.0, 1e-12);
  for (const char* f : {"quasi_static.csv", "liquid_final.csv", "liquid_angle_00.vtu", "liquid_angle_01.vtu"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::filesystem::remove_all(dir);
}

// The frozen march's fast mode at 3e4 (docs/tank.md, session 9) sat in the column beside every
// baffle's face next to the tank's wall, where the fill left the first row 1.33 l0 from the face
// (2.7 l0 from its mirrors: a void in the neighbourhood across which the operators' rows are
// poorly determined). The quasi-static fill puts the baffles' mid-planes on lattice planes: the
// first row beside each face is then within 0.9 l0 of it, the moving run's fill (offset 0.5)
// is not.
TEST(TankQuasiStatic, FillLeavesNoVoidBesideTheBaffles) {
  tank::Scene s;
  s.particles = 30000;
  auto nearest_row = [&s](double offset) {
    tank::TankState st;
    tank::prepare(s, st, 0.0, offset);
    const double half = 0.5 * s.baffle_thickness * s.T(), inner = 0.5 * s.T() * (1.0 - 2.0 * s.baffle_width);
    double worst = 0.0;  // over the heights: the largest gap between a baffle face and its first row
    for (int b = 0; b < s.baffles; ++b) {
      const double a = 2.0 * std::numbers::pi * b / s.baffles;
      const Eigen::Vector3d e(std::cos(a), std::sin(a), 0.0), t(-std::sin(a), std::cos(a), 0.0);
      for (double side : {-1.0, 1.0}) {
        double nearest = 1e9;
        for (const auto& x : st.position) {
          const double along = x.dot(e), across = side * x.dot(t) - half;
          if (along > inner + st.spacing && along < 0.5 * s.T() - st.spacing && across > 0.0)
            nearest = std::min(nearest, across);
        }
        worst = std::max(worst, nearest / st.spacing);
      }
    }
    return worst;
  };
  EXPECT_LT(nearest_row(s.qs_lattice_offset), 0.9);
  EXPECT_GT(nearest_row(0.5), 1.2);  // the void the mode grew in
}

// The stop rule (tank/stop_rule.hpp): a flat torque is not enough, the residual must be small too
// (at theta = 0.97 the torque test alone fired with the residual 7e-2: docs/tank.md, session 10).
TEST(TankQuasiStatic, StopRuleNeedsTheResidualAsWellAsAFlatTorque) {
  tank::Scene s;
  s.qs_min_steps = 20;
  s.qs_max_steps = 50;
  s.qs_tolerance = 2e-3;
  s.qs_residual_tolerance = 1e-4;
  EXPECT_FALSE(tank::quasi_static_stop(s, 30, 0.0, 7e-2).converged);  // flat torque, large residual
  EXPECT_FALSE(tank::quasi_static_stop(s, 30, 0.0, 7e-2).last);
  EXPECT_FALSE(tank::quasi_static_stop(s, 30, 1e-2, 1e-6).converged);  // small residual, torque moving
  EXPECT_FALSE(tank::quasi_static_stop(s, 30, std::numeric_limits<double>::infinity(), 1e-6).converged);
  EXPECT_FALSE(tank::quasi_static_stop(s, 19, 0.0, 1e-6).converged);  // before min_steps
  const auto ok = tank::quasi_static_stop(s, 30, 1e-3, 1e-5);
  EXPECT_TRUE(ok.converged);
  EXPECT_TRUE(ok.last);
  EXPECT_NE(ok.reason.find("converged"), std::string::npos) << ok.reason;
  const auto end = tank::quasi_static_stop(s, 50, 0.0, 7e-2);
  EXPECT_FALSE(end.converged);
  EXPECT_TRUE(end.last);
  EXPECT_NE(end.reason.find("max_steps"), std::string::npos) << end.reason;
  EXPECT_NE(end.reason.find("residual 0.07"), std::string::npos) << end.reason;
  // Anderson's rule is the residual alone, as before.
  s.qs_acceleration = "anderson";
  EXPECT_TRUE(tank::quasi_static_stop(s, 30, 1.0, 1e-5).converged);
  EXPECT_FALSE(tank::quasi_static_stop(s, 30, 0.0, 7e-2).converged);
}

// The same through a tiny run: with the torque test made loose (tolerance 0.99, met from step 11
// on, where the old torque-only rule stopped) and the residual bound tight, the march runs to
// max_steps and summary.json says it did not converge and why.
TEST(TankQuasiStatic, TinyRunWithAFlatTorqueButLargeResidualDoesNotStop) {
  tank::Scene s = tiny_quasi_static(1000, 1, 11, 13);
  s.qs_tolerance = 0.99;
  s.qs_residual_tolerance = 1e-12;
  const auto dir = test_temp_dir("pamg_tank_quasi_static_stop_test");
  std::filesystem::remove_all(dir);
  tank::run(s, {dir.string(), false, false});
  const auto j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  std::filesystem::remove_all(dir);
  EXPECT_EQ(j["steps"], 13);
  EXPECT_FALSE(j["steady"].get<bool>());
  const auto& angle = j["angles"][0];
  EXPECT_LT(angle["torque_change"].get<double>(), 0.99);  // the torque test held
  EXPECT_GT(angle["residual"].get<double>(), 1e-12);
  const std::string why = j["stop_reason"];
  EXPECT_NE(why.find("max_steps"), std::string::npos) << why;
  EXPECT_NE(why.find("residual"), std::string::npos) << why;
  EXPECT_EQ(j["residual_tolerance"].get<double>(), 1e-12);
}
