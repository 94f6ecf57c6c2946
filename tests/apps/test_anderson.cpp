// Anderson acceleration of a fixed-point iteration (flow/anderson.hpp): on affine maps
// x <- J x + c with a known fixed point, where the plain iteration diverges (an eigenvalue of J
// above 1) or creeps (one at 0.999), the accelerated one converges; its safeguard keeps the
// iterates finite when the differences become dependent; bad input is refused.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>

#include "flow/anderson.hpp"
#include "flow/frozen.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/walls.hpp"

#include "frozen_cases.hpp"

namespace flow = pamg::mps::flow;
using frozen_cases::BoxSpectrum;
using frozen_cases::Couette;
using frozen_cases::StirredBox;
using frozen_cases::spectrum;
using frozen_cases::jacobian;

namespace {
// J = Q diag(lambda) Q^T R, with Q a random rotation and R a mild non-normal shear, so that the
// modes are neither orthogonal nor aligned with the axes.
struct AffineMap {
  Eigen::MatrixXd J;
  Eigen::VectorXd c, fixed;
  std::vector<double> apply(const std::vector<double>& x) const {
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(x.size()));
    const Eigen::VectorXd y = J * xv + c;
    return {y.data(), y.data() + y.size()};
  }
  double error(const std::vector<double>& x) const {
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(x.size()));
    return (xv - fixed).norm() / fixed.norm();
  }
};

AffineMap make_map(int n, double dominant, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = u(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  const Eigen::MatrixXd q = qr.householderQ();
  Eigen::VectorXd lambda(n);
  for (int i = 0; i < n; ++i) lambda[i] = 0.98 * i / n;  // a slow spectrum, as the frozen march's
  lambda[n - 1] = dominant;
  Eigen::MatrixXd shear = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i + 1 < n; ++i) shear(i, i + 1) = 0.2;
  AffineMap f;
  f.J = shear * q * lambda.asDiagonal() * q.transpose() * shear.inverse();
  f.c = Eigen::VectorXd::NullaryExpr(n, [&]() { return u(rng); });
  f.fixed = (Eigen::MatrixXd::Identity(n, n) - f.J).partialPivLu().solve(f.c);
  return f;
}
}  // namespace

TEST(Anderson, ConvergesWhereThePlainIterationDiverges) {
  const int n = 60;
  for (double dominant : {1.05, 0.999}) {
    const auto map = make_map(n, dominant, 7);
    std::vector<double> plain(n, 0.0), x(n, 0.0);
    flow::AndersonParams p;
    p.depth = 20;
    flow::Anderson aa(n, p);
    for (int k = 0; k < 300; ++k) {
      plain = map.apply(plain);
      x = aa.next(x, map.apply(x));
    }
    EXPECT_LT(map.error(x), 1e-8) << "dominant " << dominant;
    // The plain iteration: away from the fixed point by its slow mode (0.999^300 = 0.74) or
    // off to infinity (1.05^300).
    EXPECT_GT(map.error(plain), 0.1) << "dominant " << dominant;
  }
}

TEST(Anderson, SafeguardDropsDependentDifferences) {
  // A 3-dimensional map with depth 10: after 3 differences the next ones are in their span; the
  // condition test drops columns, the iterates stay finite and at the fixed point.
  const auto map = make_map(3, 1.2, 3);
  flow::AndersonParams p;
  p.depth = 10;
  flow::Anderson aa(3, p);
  std::vector<double> x(3, 0.0);
  for (int k = 0; k < 30; ++k) {
    x = aa.next(x, map.apply(x));
    for (double v : x) ASSERT_TRUE(std::isfinite(v)) << "iteration " << k;
  }
  EXPECT_LT(map.error(x), 1e-10);
  EXPECT_GT(aa.dropped(), 0);
}

TEST(Anderson, WeightsChangeTheNormNotTheFixedPoint) {
  const int n = 20;
  const auto map = make_map(n, 1.02, 11);
  std::vector<double> w(n, 1.0);
  for (int i = 0; i < n; i += 4) w[i] = 1e-3;  // one entry in four in other units
  flow::Anderson aa(n, {}, w);
  std::vector<double> x(n, 0.0);
  for (int k = 0; k < 120; ++k) x = aa.next(x, map.apply(x));
  EXPECT_LT(map.error(x), 1e-8);
  EXPECT_LT(aa.residual(), 1e-8 * map.fixed.norm());
}

TEST(Anderson, RefusesBadInput) {
  flow::AndersonParams bad;
  bad.depth = 0;
  EXPECT_THROW(flow::Anderson(4, bad), pamg::Error);
  EXPECT_THROW(flow::Anderson(0, {}), pamg::Error);
  EXPECT_THROW(flow::Anderson(4, {}, std::vector<double>(3, 1.0)), pamg::Error);
  EXPECT_THROW(flow::Anderson(4, {}, std::vector<double>{1.0, 0.0, 1.0, 1.0}), pamg::Error);
  flow::Anderson aa(4, {});
  EXPECT_THROW(aa.next(std::vector<double>(4), std::vector<double>(5)), pamg::Error);
  EXPECT_THROW(aa.next(std::vector<double>(4), std::vector<double>(4, NAN)), pamg::Error);
}

// The frozen march itself (flow/frozen.hpp) in the smallest closed stirred vessel: a 2D box
// round a turning 12-gon, the incremental projection, the pressure fixed at one particle (the
// tank's quasi-static set-up in 2D). The plain march converges nowhere in such a vessel (its
// Jacobian has eigenvalues above 1: pressure modes next to the rotor, docs/tank.md session 10),
// so the accelerated one is checked against the fixed point solved directly from the step's
// Jacobian, built column by column from the step itself.


TEST(Anderson, FrozenStirredBoxReachesTheDirectFixedPoint) {
  const StirredBox box(10, 1.6);
  const std::size_t n = box.weight.size();
  // The fixed point (I - J) s = c by a dense LU.
  const auto [J, c] = jacobian(box);
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n) - J;
  const Eigen::VectorXd fixed = M.partialPivLu().solve(c);
  const Eigen::VectorXcd eig = J.eigenvalues();
  int above = 0;
  for (Eigen::Index i = 0; i < eig.size(); ++i) above += std::abs(eig[i]) > 1.0;
  const Eigen::VectorXd sv = M.jacobiSvd().singularValues();
  // The plain march (a power iteration on J) and the accelerated one, from rest.
  Eigen::VectorXd plain = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (int k = 0; k < 300; ++k) plain = J * plain + c;
  flow::AndersonParams ap;
  ap.depth = static_cast<int>(n);  // unbounded: GMRES on (I - J) s = c
  flow::Anderson aa(n, ap);
  std::vector<double> x(n, 0.0);
  int steps = 0;
  for (; steps < static_cast<int>(2 * n); ++steps) {
    const Eigen::VectorXd g = J * Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(n)) + c;
    x = aa.next(x, std::vector<double>(g.data(), g.data() + g.size()));
    if (aa.residual() < 1e-9 * c.norm()) break;
  }
  const Eigen::Map<const Eigen::VectorXd> xa(x.data(), static_cast<Eigen::Index>(n));
  std::printf("stirred box: %zu particles, %d eigenvalues of J above 1 (largest %.5f), singular values of I - J "
              "%.3e .. %.3e; |s*| / |c| = %.1f; plain march after 300 steps: |s - s*| / |s*| = %.3e; anderson "
              "after %d: %.3e\n", box.x.size(), above, eig.cwiseAbs().maxCoeff(), sv.minCoeff(), sv.maxCoeff(),
              fixed.norm() / c.norm(), (plain - fixed).norm() / fixed.norm(), steps, (xa - fixed).norm() / fixed.norm());
  EXPECT_GT(above, 0);  // the plain march diverges here
  EXPECT_GT((plain - fixed).norm(), 0.1 * fixed.norm());
  EXPECT_LT((xa - fixed).norm(), 1e-6 * fixed.norm());
}

// The stabilised step (FlowParams::pressure_keep = theta < 1, docs/tank.md session 10): its
// fixed point has div u = (1 - theta) dt/rho (L - D G) p, the term the plain incremental step
// (theta = 1) drops. On the same box its Jacobian's spectrum, the condition of I - J, and the
// fixed point's swirl mid-gap (mean u_theta over 0.3 < r < 0.4, by the rim speed), against the
// plain incremental march's value after 50 steps (its plateau before the modes grow)
// (frozen_cases::spectrum).
TEST(Anderson, StabilisedStepHasNoEigenvalueAboveOneOnTheStirredBox) {
  std::vector<BoxSpectrum> rs;
  for (double theta : {1.0, 0.99, 0.9, 0.5, 0.0}) {
    rs.push_back(spectrum(theta));
    const auto& r = rs.back();
    std::printf("stirred box, pressure_keep %.2f: %d eigenvalues of J above 1, largest %.5f; cond(I - J) %.2e; "
                "mid-gap u_theta / U: fixed point %.3f, plain march at step 50 %.3f; plain march after 300 "
                "steps |s - s*| / |s*| = %.2e\n",
                theta, r.above, r.largest, r.cond, r.swirl, r.plateau, r.plain_error);
  }
  // theta = 1: the modes (22 above 1, cond ~1.6e6) and a fixed point away from the plateau.
  EXPECT_GT(rs[0].above, 0);
  EXPECT_GT(rs[0].cond, 1e5);
  EXPECT_GT(std::abs(rs[0].swirl - rs[0].plateau), 0.03);
  // theta = 0.9: none above 1 (the slowest mode decays as theta: largest 0.910), cond(I - J)
  // three orders smaller, the plain march converges, and its fixed point is the plateau.
  const auto& s = rs[2];
  EXPECT_EQ(s.above, 0);
  EXPECT_LT(s.largest, 0.95);
  EXPECT_LT(s.cond, 1e4);
  EXPECT_LT(s.plain_error, 1e-10);
  EXPECT_NEAR(s.swirl, rs[0].plateau, 0.01);
  StirredBox bad(10, 1.6);
  bad.fp.pressure_keep = 1.5;
  EXPECT_THROW(bad.solver(), pamg::Error);
}

// A smooth case with an exact Stokes solution: circular Couette flow between a 48-gon of radius
// 0.2 turning at omega = 1 and a fixed one of radius 0.45, u_theta = A r + B / r. The stabilising
// term vanishes for a smooth pressure, so the fixed point's velocity error should not grow.

TEST(Anderson, StabilisedStepKeepsCouetteAccuracy) {
  std::vector<double> err, largest;
  for (double theta : {1.0, 0.9, 0.5, 0.0}) {
    const Couette cf(20, 1.6, theta);
    const auto [J, c] = jacobian(cf);
    const auto n = J.rows();
    const Eigen::VectorXd fixed = (Eigen::MatrixXd::Identity(n, n) - J).partialPivLu().solve(c);
    err.push_back(cf.error(fixed));
    largest.push_back(J.eigenvalues().cwiseAbs().maxCoeff());
    std::printf("couette, %zu particles, pressure_keep %.2f: rms |u - exact| / (omega r1) = %.3e, largest |eig J| "
                "%.5f\n", cf.x.size(), theta, err.back(), largest.back());
  }
  // The term does not cost accuracy on a smooth flow (3.5e-2 at theta = 1, 3.1e-2 with it).
  for (std::size_t k = 1; k < err.size(); ++k) EXPECT_LT(err[k], 1.05 * err[0]) << k;
  // The annulus has a stronger pressure mode (1.42 at theta = 1, 99.8 % pressure); the term
  // scales it by about theta (1.31 at 0.9), so here theta = 0.9 is not enough and 0.5 is.
  EXPECT_GT(largest[1], 1.0);
  EXPECT_LT(largest[2], 1.0);
}

// Session 12 (docs/tank.md): Anderson (depth 20, the tank's default) on the *stabilised* step of
// the stirred box. With theta < 1 the step's spectrum is (almost) inside the unit circle, so the
// accelerated march converges to the fixed point where the plain one creeps, and theta can be
// taken much closer to 1 (a weaker stabilisation) at a bounded cost. The fixed point's swirl
// mid-gap against theta says how far a weak stabilisation's fixed point is from the plain
// march's plateau (theta = 1's own fixed point is away from it, the test above).
TEST(Anderson, AcceleratedStabilisedStepOnTheStirredBox) {
  struct Row {
    double theta;
    int steps;
    double error, plain_error, swirl, plateau;
  };
  std::vector<Row> rows;
  for (double theta : {0.9, 0.97, 0.99, 1.0}) {
    StirredBox box(10, 1.6);
    box.fp.pressure_keep = theta;
    const auto [J, c] = jacobian(box);
    const auto n = J.rows();
    const Eigen::VectorXd fixed = (Eigen::MatrixXd::Identity(n, n) - J).partialPivLu().solve(c);
    flow::AndersonParams ap;
    ap.depth = 20;
    flow::Anderson aa(static_cast<std::size_t>(n), ap);
    std::vector<double> x(static_cast<std::size_t>(n), 0.0);
    Eigen::VectorXd plain = Eigen::VectorXd::Zero(n);
    Row r{theta, 0, 0.0, 0.0, frozen_cases::mid_gap_swirl(box, fixed), 0.0};
    for (; r.steps < 400; ++r.steps) {
      const Eigen::VectorXd g = J * Eigen::Map<const Eigen::VectorXd>(x.data(), n) + c;
      plain = J * plain + c;
      x = aa.next(x, std::vector<double>(g.data(), g.data() + g.size()));
      r.error = (Eigen::Map<const Eigen::VectorXd>(x.data(), n) - fixed).norm() / fixed.norm();
      if (r.error < 1e-8) break;
    }
    r.plain_error = (plain - fixed).norm() / fixed.norm();
    Eigen::VectorXd plateau = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < 50; ++k) plateau = J * plateau + c;
    r.plateau = frozen_cases::mid_gap_swirl(box, plateau);
    std::printf("stirred box, pressure_keep %.2f: anderson (depth 20) |s - s*| / |s*| %.2e after %d steps, the "
                "plain march %.2e after as many; mid-gap u_theta / U: fixed point %.4f, plain march at step 50 %.4f\n",
                theta, r.error, r.steps + 1, r.plain_error, r.swirl, r.plateau);
    rows.push_back(r);
  }
  for (int k = 0; k < 3; ++k) EXPECT_LT(rows[k].error, 1e-8) << rows[k].theta;
  // theta = 1 (eigenvalues above 1): depth 20 needs many more steps, or does not get there.
  EXPECT_GT(rows[3].steps, 2 * rows[2].steps);
  // theta = 0.97 / 0.99: the plain march is still far off when the accelerated one has converged.
  EXPECT_GT(rows[1].plain_error, 1e-4);
  EXPECT_GT(rows[2].plain_error, 1e-3);
  EXPECT_LT(rows[2].steps, 200);
  // The weaker stabilisations' fixed points stay at the plain march's plateau (theta = 1's is 0.04 off).
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(rows[k].swirl, rows[0].plateau, 0.01) << rows[k].theta;
}
