// The tank run: the liquid fill at the scene's spacing, the drive torque of an impeller started
// in liquid at rest (finite, positive: the liquid resists), a coarse run of a few steps, and the
// time loop's stop rule and outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "temp_dir.hpp"
#include "pamg/error.hpp"
#include "tank/driver.hpp"
#include "tank/run.hpp"

namespace tank = pamg::mps::tank;

TEST(TankRun, LiquidFillMatchesTheParticleCount) {
  tank::Scene s;
  s.particles = 5000;
  tank::TankState st;
  tank::prepare(s, st);
  // l0^3 per particle over the tank's volume; the fill keeps half a spacing from the walls and
  // leaves out the solids, so a little fewer.
  EXPECT_GT(st.position.size(), 0.8 * s.particles);
  EXPECT_LT(st.position.size(), 1.05 * s.particles);
  EXPECT_NEAR(st.dt * st.steps_per_revolution * s.speed, 1.0, 1e-12);
  EXPECT_LE(st.dt * std::numbers::pi * s.speed * s.swept_diameter(), s.courant * st.spacing * (1 + 1e-12));
}

TEST(TankRun, ImpellerStartedInStillLiquidNeedsAPositiveDriveTorque) {
  tank::Scene s;
  s.particles = 5000;
  tank::TankState st;
  tank::prepare(s, st);
  const auto t = tank::impeller_torque(s, st);
  ASSERT_TRUE(std::isfinite(t.drive));
  EXPECT_GT(t.drive, 0.0);
  EXPECT_GT(t.drive_viscous, 0.0);
  EXPECT_EQ(t.drive_pressure, 0.0);  // no pressure yet
  EXPECT_GT(t.power_number, 0.0);
  // Most of the impeller's area is wetted and integrated; the covered parts are dry.
  const auto& q = t.liquid_on_impeller;
  EXPECT_GT(q.area, 0.8 * (q.area + q.skipped_area));
  EXPECT_GT(q.dry_area, 0.0);
}

TEST(TankRun, CoarseRunGivesAFinitePositiveTorque) {
  tank::Scene s;
  s.particles = 3000;
  s.revolutions = 0.1;
  s.vtu_per_revolution = 0;
  const auto dir = test_temp_dir("pamg_tank_run_test");
  std::filesystem::remove_all(dir);
  tank::run(s, {dir.string(), false, false});
  for (const char* f : {"tank.obj", "tank_walls.vtu", "torque.csv", "summary.json", "liquid_final.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  const double np = j["power_number"].get<double>();
  // The liquid resists the impeller: the drive torque and Np are positive and finite.
  EXPECT_TRUE(std::isfinite(np));
  EXPECT_GT(np, 0.0);
  EXPECT_GT(j["torque"].get<double>(), 0.0);
  EXPECT_GT(j["pressure_iterations"].get<double>(), 0.0);
  EXPECT_GT(j["viscous_iterations"].get<double>(), 0.0);
  std::filesystem::remove_all(dir);
}

// The loop around a flow step, with a step that holds the liquid still (a test double, not a
// flow): the torque of a still liquid on the turning impeller repeats each revolution, so the
// run stops as steady after about one revolution; torque.csv and summary.json carry the
// columns and keys the issue names.
TEST(TankRun, DriverStopsOnASteadyTorqueAndWritesItsOutputs) {
  tank::Scene s;
  s.particles = 3000;
  s.revolutions = 3.0;
  s.steady_tolerance = 0.05;
  s.courant = 2.0;  // few steps: this tests the loop, not a flow
  tank::TankState st;
  tank::prepare(s, st);
  int calls = 0;
  const tank::FlowStep still = [&calls](tank::TankState&, double) {
    ++calls;
    return tank::StepReport{3, 0.0, 6, 0.0};
  };
  const auto dir = test_temp_dir("pamg_tank_driver_test");
  std::filesystem::remove_all(dir);
  const auto r = tank::drive(s, st, still, {dir.string(), false});
  EXPECT_EQ(calls, r.steps);
  EXPECT_GT(r.torque, 0.0);
  EXPECT_TRUE(r.steady);
  EXPECT_GE(r.revolutions, 1.0);
  EXPECT_LT(r.revolutions, 3.0);
  std::ifstream csv(dir / "torque.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,revolutions,torque,pressure,viscous,Np");
  long rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, r.steps);
  const auto j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  for (const char* key : {"particles", "polygons", "reynolds", "power_number", "np_re", "revolutions", "seconds",
                          "seconds_per_step", "pressure_iterations", "pressure_share", "viscous_iterations",
                          "viscous_share"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["polygons"], 150);
  EXPECT_DOUBLE_EQ(j["pressure_iterations"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["np_re"].get<double>(), r.power_number * s.reynolds);
  std::filesystem::remove_all(dir);
}

// Session 13: solver.pressure_keep reaches the moving run's flow step (FlowParams::pressure_keep;
// 1 and the plain projection by default), and the run writes moving.csv, one row per step with
// the control cylinders' route. Two incremental steps at theta = 1 and 0.9 from the same start
// differ in their torque: theta is in the step, not only in the summary.
TEST(TankRun, MovingPressureKeepReachesTheStepAndMovingCsvHasAStepARow) {
  tank::Scene s;
  s.particles = 2000;
  s.revolutions = 0.07;  // 2 steps (29 a revolution): the first has p^n = 0, so theta enters in the second
  s.vtu_per_revolution = 0;
  {
    tank::TankState st;
    tank::prepare(s, st);
    const auto fp = tank::flow_params(s, st);
    EXPECT_FALSE(fp.incremental);
    EXPECT_EQ(fp.pressure_keep, 1.0);
  }
  s.incremental_pressure = true;
  std::vector<double> torque;
  for (const double theta : {1.0, 0.9}) {
    s.pressure_keep = theta;
    tank::TankState st;
    tank::prepare(s, st);
    EXPECT_EQ(tank::flow_params(s, st).pressure_keep, theta);
    const auto dir = test_temp_dir("pamg_tank_theta_test");
    std::filesystem::remove_all(dir);
    tank::run(s, {dir.string(), false, false});
    const auto j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
    EXPECT_DOUBLE_EQ(j["pressure_keep"].get<double>(), theta);
    EXPECT_TRUE(j["incremental_pressure"].get<bool>());
    torque.push_back(j["torque"].get<double>());
    std::ifstream csv(dir / "moving.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header.rfind("step,revolutions,pressure_iterations,viscous_iterations,dp_max,p_max,control_torque_1", 0), 0u)
        << header;
    long rows = 0;
    for (std::string line; std::getline(csv, line);) ++rows;
    EXPECT_EQ(rows, j["steps"].get<long>());
    std::filesystem::remove_all(dir);
  }
  ASSERT_EQ(torque.size(), 2u);
  EXPECT_TRUE(std::isfinite(torque[0]) && std::isfinite(torque[1]));
  EXPECT_NE(torque[0], torque[1]);
}

// Session 14: with a control route (RunOptions::control) the stop rule watches it and the
// summary's np_re / power_number / torque are its last-revolution mean; the wall fits' values
// go to np_re_wall (their mean) and np_re_wall_last (the last step, the old np_re). A still
// liquid's wall torque repeats each revolution (steady after ~1.25 revolutions, the test
// above); the control torque here grows every step, so a rule that watched it runs to the
// scene's 3 revolutions.
TEST(TankRun, DriverWithAControlRouteStopsOnItAndReportsIt) {
  tank::Scene s;
  s.particles = 3000;
  s.revolutions = 3.0;
  s.steady_tolerance = 0.05;
  s.courant = 2.0;
  tank::TankState st;
  tank::prepare(s, st);
  const tank::FlowStep still = [](tank::TankState&, double) { return tank::StepReport{3, 0.0, 6, 0.0}; };
  std::vector<double> rev;
  tank::RunOptions o{test_temp_dir("pamg_tank_control_test").string(), false};
  std::filesystem::remove_all(o.out);
  o.control = [&rev, &s](long n, const tank::TankState& state) {
    rev.push_back(n * state.dt * s.speed);
    return tank::ControlReading{{1.0 * n, 3.0 * n}};
  };
  const auto r = tank::drive(s, st, still, o);
  EXPECT_FALSE(r.steady);
  EXPECT_NEAR(r.revolutions, 3.0, 1e-9);
  ASSERT_EQ(static_cast<long>(rev.size()), r.steps);
  // The last revolution's mean of n (cylinder 1) and 3 n (cylinder 2).
  double mean_n = 0.0;
  long count = 0;
  for (std::size_t k = 0; k < rev.size(); ++k)
    if (rev[k] > rev.back() - 1.0 + 1e-9) mean_n += static_cast<double>(k + 1), ++count;
  mean_n /= static_cast<double>(count);
  const double np_of = tank::power_number(tank::power(s.speed, 1.0), s.density, s.speed, s.swept_diameter());
  const auto j = nlohmann::json::parse(std::ifstream(std::filesystem::path(o.out) / "summary.json"));
  EXPECT_NEAR(j["torque"].get<double>(), 2.0 * mean_n, 1e-9 * mean_n);
  EXPECT_NEAR(j["np_re"].get<double>(), 2.0 * mean_n * np_of * s.reynolds, 1e-9 * mean_n * np_of);
  EXPECT_DOUBLE_EQ(j["power_number"].get<double>() * s.reynolds, j["np_re"].get<double>());
  ASSERT_EQ(j["np_re_control"].size(), 2u);
  EXPECT_NEAR(j["np_re_control"][0].get<double>(), mean_n * np_of * s.reynolds, 1e-9 * mean_n * np_of);
  EXPECT_NEAR(j["np_re_control"][1].get<double>(), 3.0 * mean_n * np_of * s.reynolds, 3e-9 * mean_n * np_of);
  EXPECT_NE(j["np_re_route"].get<std::string>().find("control cylinders"), std::string::npos);
  EXPECT_NE(j["steady_route"].get<std::string>().find("control cylinders"), std::string::npos);
  EXPECT_DOUBLE_EQ(j["np_re_wall_last"].get<double>(), r.power_number * s.reynolds);
  EXPECT_GT(j["np_re_wall"].get<double>(), 0.0);
  EXPECT_TRUE(std::isfinite(j["np_re_tank"].get<double>()));
  std::filesystem::remove_all(o.out);
}

// The moving run itself (two steps at 2000 particles): np_re is the mean of the cylinders'
// np_re_control, each the mean of moving.csv's control_torque + convective over its rows (less
// than a revolution: all of them), and np_re_wall the mean of torque.csv's Np.
TEST(TankRun, MovingRunReportsNpReThroughTheControlCylinders) {
  tank::Scene s;
  s.particles = 2000;
  s.revolutions = 0.07;
  s.vtu_per_revolution = 0;
  const auto dir = test_temp_dir("pamg_tank_moving_np_re_test");
  std::filesystem::remove_all(dir);
  tank::run(s, {dir.string(), false, false});
  const auto j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  const long steps = j["steps"].get<long>();
  ASSERT_GE(steps, 2);
  // Column k of the CSV's rows, summed.
  const auto column_sum = [&dir](const char* file, int k) {
    std::ifstream csv(dir / file);
    std::string line;
    std::getline(csv, line);
    double sum = 0.0;
    while (std::getline(csv, line)) {
      std::size_t at = 0;
      for (int c = 0; c < k; ++c) at = line.find(',', at) + 1;
      sum += std::stod(line.substr(at));
    }
    return sum;
  };
  const double np_of = tank::power_number(tank::power(s.speed, 1.0), s.density, s.speed, s.swept_diameter());
  const double n = static_cast<double>(steps), re = s.reynolds;
  const double c1 = (column_sum("moving.csv", 6) + column_sum("moving.csv", 8)) / n * np_of * re;
  const double c2 = (column_sum("moving.csv", 7) + column_sum("moving.csv", 9)) / n * np_of * re;
  EXPECT_NEAR(j["np_re_control"][0].get<double>(), c1, 1e-6 * std::abs(c1));
  EXPECT_NEAR(j["np_re_control"][1].get<double>(), c2, 1e-6 * std::abs(c2));
  EXPECT_NEAR(j["np_re"].get<double>(), 0.5 * (c1 + c2), 1e-6 * std::abs(c1 + c2));
  EXPECT_NEAR(j["np_re_wall"].get<double>(), column_sum("torque.csv", 5) / n * re, 1e-6 * j["np_re_wall"].get<double>());
  EXPECT_NE(j["np_re"].get<double>(), j["np_re_wall"].get<double>());
  EXPECT_GT(j["np_re"].get<double>(), 0.0);
  for (const char* key :
       {"np_re_route", "steady_route", "np_re_wall_last", "torque_wall", "torque_wall_last", "np_re_tank", "torque_tank"})
    EXPECT_TRUE(j.contains(key)) << key;
  std::filesystem::remove_all(dir);
}
