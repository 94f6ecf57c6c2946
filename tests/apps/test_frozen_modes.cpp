// Where the frozen step's unstable pressure modes sit, and a damping confined to them
// (FlowParams::pressure_keep_rows, flow/keep_rows.hpp; flow/frozen_modes.hpp; docs/tank.md,
// session 13). On the 2D stirred box (frozen_cases.hpp) the step's Jacobian is built exactly:
// its eigenvectors with |lambda| > 1 at theta = 1 are located by their share within k l0 of the
// turning rotor and of any wall; theta < 1 only in the rows near the rotor is checked (it does
// not remove them: a negative result kept as a test); the per-row field's default and theta = 1
// are the old step bit for bit; Arnoldi (the tank's diagnostic) is checked against the exact
// spectrum; bad values are refused naming their key.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>

#include "flow/frozen_modes.hpp"
#include "flow/keep_rows.hpp"
#include "frozen_cases.hpp"
#include "pamg/error.hpp"
#include "tank/scene.hpp"

namespace flow = pamg::mps::flow;
namespace pp = pamg::particles;
using frozen_cases::BoxSpectrum;
using frozen_cases::StirredBox;

namespace {
// Each particle's distance (in l0) to the rotor (only_moving) or to any wall, from its mirrors.
std::vector<double> distance_l0(const StirredBox& box, bool only_moving) {
  const pp::MirrorWalls<2> mw(box.walls, box.fp.radius * box.fp.spacing);
  auto d = flow::wall_distance<2>(box.walls, mw.generate(box.x), box.x, only_moving);
  for (auto& v : d) v /= box.fp.spacing;
  return d;
}

// Two frozen steps from a fixed state: the state after them.
std::vector<double> two_steps(const StirredBox& box) {
  std::vector<double> s0(box.weight.size());
  for (std::size_t i = 0; i < s0.size(); ++i) s0[i] = std::sin(0.37 * static_cast<double>(i));
  auto s = box.solver();
  flow::set_frozen_state<2>(s, box.x, s0);
  flow::frozen_step<2>(s, box.x);
  flow::frozen_step<2>(s, box.x);
  return flow::frozen_state<2>(s);
}

// The unstable modes of the box's step at theta = 1: count, and their summed share (each
// eigenvector of unit norm, weighted coordinates) in the pressure and within 1, 2, 3 l0 and the
// radius of the rotor and of any wall.
struct Unstable {
  int count = 0;
  double largest = 0.0, pressure = 0.0;
  std::vector<double> rotor, wall;
};
Unstable unstable_modes(const StirredBox& box) {
  const auto [J, c] = frozen_cases::jacobian(box);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(J);
  const auto rotor = distance_l0(box, true), wall = distance_l0(box, false);
  const std::vector<double> limits{1.0, 2.0, 3.0, box.fp.radius};
  Unstable u;
  u.rotor.assign(limits.size(), 0.0);
  u.wall.assign(limits.size(), 0.0);
  for (Eigen::Index k = 0; k < J.rows(); ++k) {
    if (std::abs(eig.eigenvalues()[k]) <= 1.0) continue;
    ++u.count;
    u.largest = std::max(u.largest, std::abs(eig.eigenvalues()[k]));
    const Eigen::VectorXcd x = eig.eigenvectors().col(k).normalized();
    const auto at_rotor = flow::mode_place(2, x, rotor, limits), at_wall = flow::mode_place(2, x, wall, limits);
    u.pressure += at_rotor.pressure;
    for (std::size_t l = 0; l < limits.size(); ++l) u.rotor[l] += at_rotor.within[l], u.wall[l] += at_wall.within[l];
  }
  if (u.count > 0) {
    u.pressure /= u.count;
    for (auto& v : u.rotor) v /= u.count;
    for (auto& v : u.wall) v /= u.count;
  }
  return u;
}

void print_unstable(int m, const Unstable& u, const std::vector<double>& rotor_rows) {
  std::printf("stirred box %d x %d, theta = 1: %d eigenvalues above 1 (largest %.5f); their mean share in the "
              "pressure %.3f; within 1 / 2 / 3 / %.1f l0 of the rotor %.3f / %.3f / %.3f / %.3f, of any wall %.3f / "
              "%.3f / %.3f / %.3f\n", m, m, u.count, u.largest, u.pressure, 3.1, u.rotor[0], u.rotor[1], u.rotor[2],
              u.rotor[3], u.wall[0], u.wall[1], u.wall[2], u.wall[3]);
  std::printf("  rows within 1 / 2 / 3 / 3.1 l0 of the rotor: %.0f / %.0f / %.0f / %.0f\n", rotor_rows[0],
              rotor_rows[1], rotor_rows[2], rotor_rows[3]);
}

std::vector<double> rows_within(const StirredBox& box) {
  const auto d = distance_l0(box, true);
  std::vector<double> r;
  for (double lim : {1.0, 2.0, 3.0, 3.1}) r.push_back(static_cast<double>(std::count_if(d.begin(), d.end(), [&](double v) { return v <= lim; })));
  return r;
}

// The confined damping on the box: theta in the rows within `distance` l0 of the rotor (0: every
// row that sees one of its mirrors), 1 elsewhere.
BoxSpectrum confined(int m, double theta, double distance, int* kept = nullptr) {
  StirredBox box(m, 1.6);
  box.fp.pressure_keep = theta;
  box.fp.pressure_keep_rows = flow::KeepRows::moving_walls;
  box.fp.pressure_keep_distance = distance;
  if (kept) {
    const pp::MirrorWalls<2> mw(box.walls, box.fp.radius * box.fp.spacing);
    const auto field = flow::pressure_keep_field<2>(box.walls, mw.generate(box.x), box.x, box.fp.pressure_keep_rows,
                                                    theta, distance * box.fp.spacing);
    *kept = static_cast<int>(std::count_if(field.begin(), field.end(), [](double k) { return k < 1.0; }));
  }
  return frozen_cases::spectrum(box);
}
}  // namespace

// The option's default (all rows) is the scalar step; a field of ones (theta = 1 in the rows near
// the rotor) is the same step bit for bit; a field that covers every row gives the scalar
// theta's step to rounding (grad(theta p) against theta grad p).
TEST(FrozenModes, KeptRowsDefaultAndThetaOneAreTheSameStep) {
  StirredBox box(8, 1.6);
  EXPECT_EQ(box.fp.pressure_keep_rows, flow::KeepRows::all);
  const auto plain = two_steps(box);
  box.fp.pressure_keep_rows = flow::KeepRows::moving_walls;
  EXPECT_EQ(two_steps(box), plain);  // theta = 1 in the field: 1 * p is p
  box.fp.pressure_keep = 0.9;
  box.fp.pressure_keep_rows = flow::KeepRows::all;
  const auto scalar = two_steps(box);
  box.fp.pressure_keep_rows = flow::KeepRows::walls;  // every row of the 8 x 8 box sees a wall
  {
    auto s = box.solver();
    s.step();
    ASSERT_EQ(s.pressure_keep_field().size(), box.x.size());
    for (double k : s.pressure_keep_field()) ASSERT_EQ(k, 0.9);
  }
  const auto field = two_steps(box);
  double diff = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < field.size(); ++i)
    diff = std::max(diff, std::abs(field[i] - scalar[i])), norm = std::max(norm, std::abs(scalar[i]));
  EXPECT_LT(diff, 1e-9 * norm);
  EXPECT_NE(scalar, plain);
}

// theta = 1's unstable modes on the 10 x 10 box: nearly all pressure, and not concentrated at the
// rotor: their share within 2 l0 of it (0.51) is close to the share of the rows there (36 of 84,
// 0.43), within 1 l0 0.28 against 16 of 84 (0.19). (Every row of this small box is within 2 l0 of
// some wall, so "at the walls" is all the box can say; the tank: docs/tank.md, session 13.)
TEST(FrozenModes, UnstableModesAreNotConcentratedAtTheRotor) {
  const StirredBox box(10, 1.6);
  const auto u = unstable_modes(box);
  const auto rows = rows_within(box);
  print_unstable(10, u, rows);
  const double n = static_cast<double>(box.x.size());
  EXPECT_GT(u.count, 0);
  EXPECT_GT(u.pressure, 0.9);
  EXPECT_GT(u.wall[1], 0.95);               // within 2 l0 of some wall
  EXPECT_LT(u.rotor[1], 1.5 * rows[1] / n);  // the rotor's share about its rows' share
  EXPECT_LT(u.rotor[0], 2.0 * rows[0] / n);
}

// theta < 1 only in the rows near the rotor does not remove the box's unstable eigenvalues: in the
// 64 of 84 rows that see the rotor's mirrors theta = 0.9 leaves one above 1, larger than theta = 1's
// largest (1.045 against 1.011: the jump of theta makes a mode of its own); in the 36 within 2 l0,
// three (1.00005). A global theta = 0.9 leaves none (Anderson.StabilisedStep...).
TEST(FrozenModes, DampingOnlyTheRotorRowsLeavesEigenvaluesAboveOne) {
  const StirredBox box(10, 1.6);
  for (double distance : {0.0, 2.0}) {
    int kept = 0;
    const auto r = confined(10, 0.9, distance, &kept);
    std::printf("stirred box 10 x 10, theta 0.9 in the %d of %zu rows within %.1f l0 of the rotor: %d eigenvalues "
                "above 1, largest %.5f; cond(I - J) %.2e; mid-gap u_theta / U: fixed point %.4f, plain march at step "
                "50 %.4f; plain march after 300 |s - s*| / |s*| %.2e\n", kept, box.x.size(), distance, r.above,
                r.largest, r.cond, r.swirl, r.plateau, r.plain_error);
    EXPECT_LT(kept, static_cast<int>(box.x.size()));
    EXPECT_GT(kept, 0);
    EXPECT_GT(r.above, 0) << distance;
    EXPECT_GT(r.largest, 1.0) << distance;
    EXPECT_GT(r.plain_error, 0.1) << distance;  // the plain march does not converge
  }
}

// Arnoldi (the tank's diagnostic) on the box's step against the exact spectrum.
TEST(FrozenModes, ArnoldiFindsTheLargestEigenvalueOfTheBox) {
  const StirredBox box(10, 1.6);
  const auto [J, c] = frozen_cases::jacobian(box);
  const double exact = J.eigenvalues().cwiseAbs().maxCoeff();
  std::vector<double> start(box.weight.size());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& v : start) v = u(rng);
  auto s = box.solver();
  const auto modes = flow::frozen_modes<2>(s, box.x, box.weight, start, 120);
  std::printf("stirred box 10 x 10, theta = 1: largest |lambda| %.6f exact, Arnoldi (120 steps) %.6f (residual %.2e)\n",
              exact, std::abs(modes.values[0]), modes.residuals[0]);
  EXPECT_NEAR(std::abs(modes.values[0]), exact, 1e-3);
  EXPECT_THROW(flow::frozen_modes<2>(s, box.x, box.weight, std::vector<double>(3, 1.0), 10), pamg::Error);
}

TEST(FrozenModes, BadValuesAreRefusedWithTheirKey) {
  StirredBox box(8, 1.6);
  box.fp.pressure_keep_distance = -1.0;
  EXPECT_THROW(box.solver(), pamg::Error);
  EXPECT_THROW(flow::keep_rows_from("rotor", "x"), pamg::Error);
  namespace tank = pamg::mps::tank;
  auto refusal = [](const std::string& text) {
    try {
      (void)tank::parse_scene(text, "t.toml");
    } catch (const pamg::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal("[quasi_static]\npressure_keep_rows = \"rotor\"\n").find("quasi_static.pressure_keep_rows"),
            std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\npressure_keep_distance = -1.0\n").find("quasi_static.pressure_keep_distance"),
            std::string::npos);
  EXPECT_NE(refusal("[quasi_static]\nmodes = -3\n").find("quasi_static.modes"), std::string::npos);
  const tank::Scene d;
  EXPECT_EQ(d.qs_pressure_keep_rows, "all");
  EXPECT_EQ(d.qs_modes, 0);
  const auto s = tank::parse_scene("[quasi_static]\npressure_keep_rows = \"moving_walls\"\npressure_keep_distance = 2.0\nmodes = 40\n", "t.toml");
  EXPECT_EQ(s.qs_pressure_keep_rows, "moving_walls");
  EXPECT_DOUBLE_EQ(s.qs_pressure_keep_distance, 2.0);
  EXPECT_EQ(s.qs_modes, 40);
}

// The numbers of docs/tank.md session 13 (10 x 10 and 16 x 16, 84 and 212 particles; ~1 min):
// run with --gtest_also_run_disabled_tests --gtest_filter='*BoxTables*'.
TEST(FrozenModes, DISABLED_BoxTables) {
  for (int m : {10, 16}) {
    const StirredBox box(m, 1.6);
    print_unstable(m, unstable_modes(box), rows_within(box));
    for (double distance : {0.0, 1.0, 2.0, 3.0})
      for (double theta : {0.9, 0.97, 0.99}) {
        int kept = 0;
        const auto r = confined(m, theta, distance, &kept);
        std::printf("stirred box %d x %d, theta %.2f in %d of %zu rows within %.1f l0 of the rotor: %d above 1, "
                    "largest %.5f, cond %.2e, swirl fixed point %.4f, plain at 50 %.4f\n", m, m, theta, kept,
                    box.x.size(), distance, r.above, r.largest, r.cond, r.swirl, r.plateau);
      }
  }
}
