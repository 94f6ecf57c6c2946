// The tank's scene file: the committed scenes/tank.toml is the defaults, and bad values are
// refused naming their key (negative sizes, a blade longer than the gap to the baffles, a
// Reynolds number outside the laminar range, unknown keys).
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "pamg/error.hpp"
#include "tank/scene.hpp"

namespace tank = pamg::mps::tank;

namespace {
// The message of the error parse_scene throws for `text`, or "" when it is accepted.
std::string refusal(const std::string& text) {
  try {
    (void)tank::parse_scene(text, "test.toml");
  } catch (const pamg::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// scenes/tank_quasi_static.toml: the settings of session 12's converged runs (docs/tank.md), the
// rest the defaults.
TEST(TankScene, CommittedQuasiStaticFileHasTheMeasuredSettings) {
  const auto s = tank::load_scene(std::string(PAMG_SOURCE_DIR) + "/scenes/tank_quasi_static.toml");
  const tank::Scene d;
  EXPECT_EQ(s.mode, "quasi_static");
  EXPECT_EQ(s.qs_acceleration, "anderson");
  EXPECT_EQ(s.qs_anderson_depth, 20);
  EXPECT_DOUBLE_EQ(s.qs_pressure_keep, 0.99);
  EXPECT_DOUBLE_EQ(s.qs_residual_tolerance, 1e-4);
  EXPECT_EQ(s.qs_min_steps, 1);
  EXPECT_EQ(s.qs_angles, 3);
  EXPECT_EQ(s.particles, d.particles);
  EXPECT_DOUBLE_EQ(s.qs_dt, d.qs_dt);
  EXPECT_EQ(s.qs_fill, d.qs_fill);
}

TEST(TankScene, CommittedFileIsTheDefaults) {
  const auto s = tank::load_scene(std::string(PAMG_SOURCE_DIR) + "/scenes/tank.toml");
  const tank::Scene d;
  EXPECT_DOUBLE_EQ(s.tank_diameter, d.tank_diameter);
  EXPECT_DOUBLE_EQ(s.impeller_diameter, d.impeller_diameter);
  EXPECT_DOUBLE_EQ(s.clearance, d.clearance);
  EXPECT_EQ(s.tank_sides, d.tank_sides);
  EXPECT_EQ(s.particles, d.particles);
  EXPECT_DOUBLE_EQ(s.reynolds, 1.0);
  EXPECT_EQ(s.top, tank::Top::lid);
  EXPECT_EQ(s.mode, d.mode);
  EXPECT_EQ(s.cycle_coefficients, d.cycle_coefficients);
  EXPECT_EQ(s.incremental_pressure, d.incremental_pressure);
  EXPECT_DOUBLE_EQ(s.pressure_keep, d.pressure_keep);
  EXPECT_EQ(s.pressure_anchor, d.pressure_anchor);
  EXPECT_EQ(s.qs_angles, d.qs_angles);
  EXPECT_DOUBLE_EQ(s.qs_dt, d.qs_dt);
  EXPECT_EQ(s.qs_max_steps, d.qs_max_steps);
  EXPECT_DOUBLE_EQ(s.qs_pressure_keep, d.qs_pressure_keep);
  EXPECT_EQ(s.qs_increment_wall, d.qs_increment_wall);
  EXPECT_DOUBLE_EQ(s.qs_stabilisation, d.qs_stabilisation);
  EXPECT_EQ(s.qs_stabilisation_rows, d.qs_stabilisation_rows);
  EXPECT_EQ(s.qs_stabilisation_form, d.qs_stabilisation_form);
  EXPECT_EQ(s.qs_min_steps, d.qs_min_steps);
  EXPECT_DOUBLE_EQ(s.qs_tolerance, d.qs_tolerance);
}

TEST(TankScene, DerivedQuantitiesFollowTheStandardProportions) {
  const tank::Scene s;
  EXPECT_NEAR(s.D(), 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(s.swept_diameter(), s.D(), 1e-15);  // 3D/8 + D/8 = D/2
  EXPECT_NEAR(s.kinematic_viscosity(), 1.0 / 9.0, 1e-15);  // nu = N D^2 / Re
  EXPECT_NEAR(s.H(), s.T(), 0.0);
}

TEST(TankScene, NegativeSizesAreRefusedWithTheirKey) {
  for (const char* key : {"tank_diameter", "baffle_width", "blade_height", "blade_thickness", "disk_diameter",
                          "hub_diameter", "shaft_diameter", "clearance", "impeller_diameter"}) {
    const std::string msg = refusal(std::string("[geometry]\n") + key + " = -0.1\n");
    EXPECT_NE(msg.find(std::string("geometry.") + key), std::string::npos) << key << ": " << msg;
    EXPECT_NE(msg.find("test.toml"), std::string::npos) << msg;
  }
  EXPECT_NE(refusal("[fluid]\ndensity = -1.0\n").find("fluid.density"), std::string::npos);
  EXPECT_NE(refusal("[particles]\nparticles = -5\n").find("particles.particles"), std::string::npos);
  EXPECT_NE(refusal("[particles]\ndensity_relaxation = 2\n").find("particles.density_relaxation"),
            std::string::npos);
  EXPECT_NE(refusal("[particles]\nshifting_limit = -0.1\n").find("particles.shifting_limit"), std::string::npos);
}

TEST(TankScene, BladeLongerThanTheGapToTheBafflesIsRefused) {
  // Disk rim at 3D/8 = T/8, baffles from 0.4 T: gap 0.275 T = 0.825 D. A blade of 2 D, centred
  // on the rim, would reach 1 D beyond it.
  const std::string msg = refusal("[geometry]\nblade_length = 0.7\ndisk_diameter = 0.75\nimpeller_diameter = 0.6\n");
  EXPECT_NE(msg.find("geometry.blade_length"), std::string::npos) << msg;
  EXPECT_NE(msg.find("gap"), std::string::npos) << msg;
  // Without baffles the gap is to the wall and the same blade fits less badly, still refused.
  const std::string wall = refusal("[geometry]\nbaffles = 0\nblade_length = 0.9\nimpeller_diameter = 0.6\n");
  EXPECT_NE(wall.find("geometry.blade_length"), std::string::npos) << wall;
  // The standard blade fits.
  EXPECT_EQ(refusal("[geometry]\nblade_length = 0.25\n"), "");
}

TEST(TankScene, ReynoldsOutsideTheLaminarRangeIsRefused) {
  for (const char* re : {"0.0", "-1.0", "50.0", "1000.0"}) {
    const std::string msg = refusal(std::string("[fluid]\nreynolds = ") + re + "\n");
    EXPECT_NE(msg.find("fluid.reynolds"), std::string::npos) << re << ": " << msg;
    EXPECT_NE(msg.find("laminar"), std::string::npos) << msg;
  }
  EXPECT_EQ(refusal("[fluid]\nreynolds = 10.0\n"), "");
}

TEST(TankScene, UnknownKeysAndBadEnumsAreRefused) {
  EXPECT_NE(refusal("[geometry]\nbafle_width = 0.1\n").find("geometry.bafle_width"), std::string::npos);
  EXPECT_NE(refusal("[geometry]\ntop = \"open\"\n").find("geometry.top"), std::string::npos);
  EXPECT_NE(refusal("[solver]\npressure_solver = \"magic\"\n").find("solver.pressure_solver"), std::string::npos);
  EXPECT_NE(refusal("[geometry]\nclearance = 0.01\n").find("geometry.clearance"), std::string::npos);
}

TEST(TankScene, QuasiStaticKeysAreReadAndRefusedWithTheirKey) {
  const auto s = tank::parse_scene("[solver]\nmode = \"quasi_static\"\n[quasi_static]\nangles = 4\ndt = 2.0\n", "t.toml");
  EXPECT_TRUE(s.quasi_static());
  EXPECT_EQ(s.qs_angles, 4);
  EXPECT_DOUBLE_EQ(s.qs_dt, 2.0);
  EXPECT_FALSE(tank::Scene{}.quasi_static());
  EXPECT_NE(refusal("[solver]\nmode = \"frozen\"\n").find("solver.mode"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nangles = 0\n").find("quasi_static.angles"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nangles = 3\nfirst_angle = 3\n").find("quasi_static.first_angle"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nfirst_angle = -1\n").find("quasi_static.first_angle"), std::string::npos);
  EXPECT_EQ(tank::parse_scene("[quasi_static]\nangles = 3\nfirst_angle = 1\n", "t.toml").qs_first_angle, 1);
  EXPECT_NE(refusal("[quasi_static]\ndt = -1.0\n").find("quasi_static.dt"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\ntolerance = 0.0\n").find("quasi_static.tolerance"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nmin_steps = 300\n").find("quasi_static.min_steps"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nstep = 3\n").find("quasi_static.step"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nlattice_offset = 1.5\n").find("quasi_static.lattice_offset"), std::string::npos);
  EXPECT_DOUBLE_EQ(tank::parse_scene("[quasi_static]\nlattice_offset = 0.5\n", "t.toml").qs_lattice_offset, 0.5);
  const auto a = tank::parse_scene("[quasi_static]\nacceleration = \"anderson\"\nanderson_depth = 7\n", "t.toml");
  EXPECT_EQ(a.qs_acceleration, "anderson");
  EXPECT_EQ(a.qs_anderson_depth, 7);
  EXPECT_NE(refusal("[quasi_static]\nacceleration = \"gmres\"\n").find("quasi_static.acceleration"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nanderson_depth = 0\n").find("quasi_static.anderson_depth"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nresidual_tolerance = 2.0\n").find("quasi_static.residual_tolerance"),
            std::string::npos);
  // The session-10 fill (tank/fill.hpp).
  EXPECT_EQ(tank::Scene{}.qs_fill, "conforming");
  EXPECT_EQ(tank::parse_scene("[quasi_static]\nfill = \"lattice\"\n", "t.toml").qs_fill, "lattice");
  EXPECT_NE(refusal("[quasi_static]\nfill = \"hex\"\n").find("quasi_static.fill"), std::string::npos);
  // The moving run's fill (session 14, blade14): the lattice unless asked.
  EXPECT_EQ(tank::Scene{}.fill, "lattice");
  EXPECT_EQ(tank::parse_scene("[particles]\nfill = \"conforming\"\n", "t.toml").fill, "conforming");
  EXPECT_NE(refusal("[particles]\nfill = \"hex\"\n").find("particles.fill"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nfill_min_spacing = 0.1\n").find("quasi_static.fill_min_spacing"), std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nfill_min_spacing = 1.0\n").find("quasi_static.fill_min_spacing"), std::string::npos);
  EXPECT_DOUBLE_EQ(tank::Scene{}.qs_pressure_keep, 1.0);
  EXPECT_DOUBLE_EQ(tank::parse_scene("[quasi_static]\npressure_keep = 0.5\n", "t.toml").qs_pressure_keep, 0.5);
  // Session 11: the increment's wall closure.
  EXPECT_EQ(tank::Scene{}.qs_increment_wall, "neumann");
  EXPECT_EQ(tank::parse_scene("[quasi_static]\nincrement_wall = \"consistent\"\n", "t.toml").qs_increment_wall,
            "consistent");
  EXPECT_NE(refusal("[quasi_static]\nincrement_wall = \"dirichlet\"\n").find("quasi_static.increment_wall"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(tank::Scene{}.qs_stabilisation, 0.0);
  EXPECT_DOUBLE_EQ(tank::parse_scene("[quasi_static]\nstabilisation = 0.2\n", "t.toml").qs_stabilisation, 0.2);
  EXPECT_NE(refusal("[quasi_static]\nstabilisation = -0.1\n").find("quasi_static.stabilisation"), std::string::npos);
  EXPECT_EQ(tank::parse_scene("[quasi_static]\nstabilisation_rows = \"interior\"\n", "t.toml").qs_stabilisation_rows,
            "interior");
  EXPECT_NE(refusal("[quasi_static]\nstabilisation_rows = \"walls\"\n").find("quasi_static.stabilisation_rows"),
            std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nstabilisation_form = \"grad\"\n").find("quasi_static.stabilisation_form"),
            std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\npressure_keep = 1.5\n").find("quasi_static.pressure_keep"), std::string::npos);
}

TEST(TankScene, SymmetryPeriodIsThatOfBladesAndBaffles) {
  tank::Scene s;
  EXPECT_NEAR(s.symmetry_period(), std::numbers::pi / 6.0, 1e-15);  // 6 blades, 4 baffles: 30 degrees
  s.baffles = 0;
  EXPECT_NEAR(s.symmetry_period(), std::numbers::pi / 3.0, 1e-15);  // the blades' 60 degrees
}

TEST(TankScene, CycleCoefficientsKeyIsReadAndABadValueRefused) {
  EXPECT_EQ(tank::Scene{}.cycle_coefficients, "fixed");
  EXPECT_EQ(tank::parse_scene("[solver]\ncycle_coefficients = \"fixed\"\n", "t.toml").cycle_coefficients, "fixed");
  EXPECT_EQ(tank::parse_scene("[solver]\ncycle_coefficients = \"adaptive\"\n", "t.toml").cycle_coefficients,
            "adaptive");
  const std::string e = refusal("[solver]\ncycle_coefficients = \"linear\"\n");
  EXPECT_NE(e.find("solver.cycle_coefficients"), std::string::npos) << e;
  EXPECT_NE(e.find("linear"), std::string::npos) << e;
}

// Session 13: the moving run's theta (solver.pressure_keep). 1 by default (the step as before);
// below 1 it needs the incremental step, and the quasi-static run has its own key.
TEST(TankScene, MovingPressureKeepNeedsTheIncrementalStep) {
  EXPECT_DOUBLE_EQ(tank::Scene{}.pressure_keep, 1.0);
  const auto s = tank::parse_scene("[solver]\nincremental_pressure = true\npressure_keep = 0.97\n", "t.toml");
  EXPECT_DOUBLE_EQ(s.pressure_keep, 0.97);
  EXPECT_TRUE(s.incremental_pressure);
  const std::string plain = refusal("[solver]\npressure_keep = 0.99\n");
  EXPECT_NE(plain.find("solver.pressure_keep"), std::string::npos) << plain;
  EXPECT_NE(plain.find("solver.incremental_pressure = true"), std::string::npos) << plain;
  EXPECT_NE(plain.find("test.toml"), std::string::npos) << plain;
  const std::string range = refusal("[solver]\nincremental_pressure = true\npressure_keep = 1.5\n");
  EXPECT_NE(range.find("solver.pressure_keep"), std::string::npos) << range;
  const std::string qs =
      refusal("[solver]\nmode = \"quasi_static\"\nincremental_pressure = true\npressure_keep = 0.9\n");
  EXPECT_NE(qs.find("quasi_static.pressure_keep"), std::string::npos) << qs;
  // 1 is accepted without the incremental step: it is the plain projection's default.
  EXPECT_EQ(refusal("[solver]\npressure_keep = 1.0\n"), "");
}

// Session 14: solver.pressure_anchor, "particle" by default; the three names are taken, another
// is refused naming the key, and the quasi-static run (its own bulk reference) refuses the others.
TEST(TankScene, PressureAnchorIsOneOfThreeAndTheMovingRuns) {
  EXPECT_EQ(tank::Scene{}.pressure_anchor, "particle");
  for (const char* a : {"particle", "fixed_point", "consistent"})
    EXPECT_EQ(refusal(std::string("[solver]\npressure_anchor = \"") + a + "\"\n"), "") << a;
  const std::string bad = refusal("[solver]\npressure_anchor = \"mean\"\n");
  EXPECT_NE(bad.find("solver.pressure_anchor"), std::string::npos) << bad;
  const std::string qs = refusal("[solver]\nmode = \"quasi_static\"\npressure_anchor = \"consistent\"\n");
  EXPECT_NE(qs.find("moving run"), std::string::npos) << qs;
}

// Session 15: quasi_static.pressure_anchor, "particle" by default (the step as before) or
// "consistent" (the frozen step's PPE source made consistent); another value is refused naming
// the key, and the moving run's solver.pressure_anchor points the quasi-static run to it.
TEST(TankScene, QuasiStaticPressureAnchorIsReadAndRefusedWithItsKey) {
  EXPECT_EQ(tank::Scene{}.qs_pressure_anchor, "particle");
  EXPECT_EQ(tank::parse_scene("[quasi_static]\npressure_anchor = \"consistent\"\n", "t.toml").qs_pressure_anchor,
            "consistent");
  for (const char* a : {"fixed_point", "mean", ""}) {
    const std::string bad = refusal(std::string("[quasi_static]\npressure_anchor = \"") + a + "\"\n");
    EXPECT_NE(bad.find("quasi_static.pressure_anchor"), std::string::npos) << a << ": " << bad;
  }
  const std::string qs = refusal("[solver]\nmode = \"quasi_static\"\npressure_anchor = \"consistent\"\n");
  EXPECT_NE(qs.find("quasi_static.pressure_anchor"), std::string::npos) << qs;
}

// Session 16: quasi_static.pressure_force, "lsmps" by default (the step as before) or
// "conservative" (flow/conservative_gradient.hpp), into the frozen step's FlowParams; another
// value is refused naming the key.
TEST(TankScene, QuasiStaticPressureForceIsReadAndRefusedWithItsKey) {
  EXPECT_EQ(tank::Scene{}.qs_pressure_force, "lsmps");
  EXPECT_EQ(tank::parse_scene("[quasi_static]\npressure_force = \"conservative\"\n", "t.toml").qs_pressure_force,
            "conservative");
  for (const char* a : {"symmetric", "LSMPS", ""}) {
    const std::string bad = refusal(std::string("[quasi_static]\npressure_force = \"") + a + "\"\n");
    EXPECT_NE(bad.find("quasi_static.pressure_force"), std::string::npos) << a << ": " << bad;
  }
}
