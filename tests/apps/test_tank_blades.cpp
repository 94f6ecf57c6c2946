// What the blades do to the liquid next to them: the time loop hands the flow step the walls
// where they are at the step's start (a particle moving with a blade is never overrun by it),
// the swept-band counts of ring.csv, and the linear systems a run writes for the solver study.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "temp_dir.hpp"
#include "pamg/io.hpp"
#include "tank/balance.hpp"
#include "tank/diagnostics.hpp"
#include "tank/driver.hpp"
#include "tank/run.hpp"

namespace tank = pamg::mps::tank;
using V3 = Eigen::Vector3d;

namespace {
// A point at radius r, height z, `ahead` (m) in front of blade 0's front face at impeller angle a.
V3 in_front_of_blade(const tank::Scene& s, double r, double z, double ahead, double a) {
  const double y = 0.5 * s.blade_thickness * s.D() + ahead;  // blade 0's front face is y = w/2
  return Eigen::AngleAxisd(a, V3::UnitZ()) * V3(r, y, z);
}
}  // namespace

// A particle a fifth of a spacing in front of a blade, carried round with the impeller: the flow
// step must see it in the liquid, in front of the blade, every step. With the impeller turned
// before the step (the order this replaced) the blade tip travels courant l0 = l0/2 per step
// and the step saw it inside the blade or behind it.
TEST(TankBlades, TheStepSeesTheWallsAtItsStartAndABladeNeverOverrunsTheLiquidMovingWithIt) {
  tank::Scene s;
  s.particles = 3000;
  s.revolutions = 0.2;
  s.steady_tolerance = 1e-9;
  s.vtu_per_revolution = 0;
  tank::TankState st;
  tank::prepare(s, st);
  const double r = 0.95 * 0.5 * s.swept_diameter(), z = s.clearance * s.T() + 0.05 * s.D();
  st.position.assign(1, in_front_of_blade(s, r, z, 0.2 * st.spacing, 0.0));
  st.velocity.assign(1, V3::Zero());
  st.pressure.assign(1, 0.0);
  const tank::SweptBand band(s);
  const double turn = s.omega() * st.dt;
  ASSERT_GT(turn * r, 0.4 * st.spacing);  // the blade moves more than twice the gap per step
  int calls = 0;
  const tank::FlowStep rigid = [&](tank::TankState& state, double) {
    EXPECT_NEAR(state.geometry.impeller_angle, calls * turn, 1e-12) << "call " << calls;
    EXPECT_GT(state.geometry.clearance(state.position[0]), 0.15 * state.spacing) << "call " << calls;
    EXPECT_EQ(band.side(state.position[0], state.geometry.impeller_angle), 1) << "call " << calls;
    state.position[0] = Eigen::AngleAxisd(turn, V3::UnitZ()) * state.position[0];
    ++calls;
    return tank::StepReport{};
  };
  const auto dir = test_temp_dir("pamg_tank_blades_test");
  std::filesystem::remove_all(dir);
  const auto res = tank::drive(s, st, rigid, {dir.string(), false, false});
  EXPECT_EQ(calls, res.steps);
  EXPECT_GT(calls, 3);
  std::filesystem::remove_all(dir);
}

TEST(TankBlades, SweptBandCountsSidesAndCrossings) {
  tank::Scene s;
  const tank::SweptBand band(s);
  const double D = s.D(), c = s.clearance * s.T();
  EXPECT_NEAR(band.r_in, D / 4, 1e-12);
  EXPECT_NEAR(band.r_out, D / 2, 1e-12);
  EXPECT_NEAR(band.z_hi - band.z_lo, D / 5, 1e-12);
  const double l0 = 0.02;
  std::vector<V3> x = {in_front_of_blade(s, 0.4 * D, c + 0.05 * D, 0.01, 0.0),   // ahead of blade 0
                       in_front_of_blade(s, 0.4 * D, c + 0.05 * D, -0.02, 0.0),  // behind it
                       V3(0.4 * D, 0.0, c + 0.2 * D),                            // above the band
                       V3(0.6 * D, 0.0, c)};                                     // beyond the tips
  EXPECT_EQ(band.count(x), 2);
  EXPECT_EQ(band.side(x[0], 0.0), 1);
  EXPECT_EQ(band.side(x[1], 0.0), -1);
  EXPECT_EQ(band.side(x[2], 0.0), 0);
  // The impeller turns past the first particle (0.1 rad at r = 0.4 D is 0.013 m > 0.01 m).
  EXPECT_EQ(tank::count_crossings(band, x, 0.0, x, 0.1), 1);
  EXPECT_EQ(tank::count_crossings(band, x, 0.0, x, 0.0), 0);
  // A whole pitch on: every particle is where it was relative to the blades.
  EXPECT_EQ(tank::count_crossings(band, x, 0.0, x, 2.0 * std::numbers::pi / s.blades), 0);
  // A uniform liquid's count: the band's volume less the solids', over l0^3.
  const double expected = (std::numbers::pi * (D * D / 4 - D * D / 16) * D / 5 -
                           std::numbers::pi * (9 * D * D / 64 - D * D / 16) * 0.02 * D - 6 * (D / 4) * (D / 5) * 0.02 * D) /
                          (l0 * l0 * l0);
  EXPECT_NEAR(band.uniform_count(l0), expected, 1e-9 * expected);
  // Grown by a margin of 0.15 D the band reaches in to r = 0.1 D, past the hub's radius D/8:
  // the hub's outer ring (its whole height D/4) and the whole disk annulus count too.
  const double m = 0.15 * D;
  const tank::SweptBand wide(s, m);
  const double r1 = D / 4 - m, r2 = D / 2 + m, hr = D / 8;
  const double wide_expected = (std::numbers::pi * (r2 * r2 - r1 * r1) * (D / 5 + 2 * m) -
                                std::numbers::pi * (9 * D * D / 64 - hr * hr) * 0.02 * D -
                                std::numbers::pi * (hr * hr - r1 * r1) * D / 4 - 6 * (D / 4) * (D / 5) * 0.02 * D) /
                               (l0 * l0 * l0);
  EXPECT_NEAR(wide.uniform_count(l0), wide_expected, 1e-9 * wide_expected);
  tank::TankState st;
  tank::prepare(s, st);
  EXPECT_EQ(tank::count_in_solids(st.geometry, st.position), 0);
  EXPECT_EQ(tank::count_in_solids(st.geometry, {V3(0.4 * D, 0.0, c)}), 1);  // inside blade 0
}

// --dump-systems: the step's three viscous systems and its pressure system as Matrix Market,
// square with one row per particle, with their right-hand sides. --torque-balance on the same
// run: the impeller turned back to where the run ended gives the run's last drive torque again.
TEST(TankBlades, DumpedSystemsReadBackAndTheTorqueBalanceFindsTheRunsLastTorque) {
  tank::Scene s;
  s.particles = 3000;
  s.revolutions = 0.05;
  s.vtu_per_revolution = 0;
  const auto dir = test_temp_dir("pamg_tank_dump_test");
  std::filesystem::remove_all(dir);
  tank::RunOptions o;
  o.out = dir.string();
  o.progress = o.plot = false;
  o.dump_steps = {2};
  tank::run(s, o);
  tank::TankState st;
  tank::prepare(s, st);
  const auto n = static_cast<pamg::index_t>(st.position.size());
  for (const char* name : {"viscous_x", "viscous_y", "viscous_z", "pressure"}) {
    const std::string base = (dir / "systems" / (std::string("step_2_") + name)).string();
    const auto a = pamg::read_matrix_market(base + ".mtx");
    EXPECT_EQ(a.rows, n) << name;
    EXPECT_EQ(a.cols, n) << name;
    EXPECT_GT(a.nnz(), 20 * static_cast<pamg::offset_t>(n)) << name;
    EXPECT_EQ(pamg::read_matrix_market_vector(base + "_rhs.mtx").size(), static_cast<std::size_t>(n)) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "systems" / "step_1_pressure.mtx"));
  const auto j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  const auto b = tank::torque_balance(s, dir.string());
  // The run's last wall-fit torque (summary.json's torque is the cylinders' since session 14).
  const double last = j["torque_wall_last"].get<double>();
  EXPECT_NEAR(b.impeller_drive, last, 1e-6 * std::abs(last));
  EXPECT_TRUE(std::isfinite(b.on_tank.total));
  EXPECT_GT(b.on_tank.area, 0.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "torque_balance.json"));
  std::filesystem::remove_all(dir);
}
