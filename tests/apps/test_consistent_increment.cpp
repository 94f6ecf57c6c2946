// The consistent increment (FlowParams::consistent_increment, docs/tank.md session 11): with a kept
// pressure fraction theta < 1 the frozen march's fixed point has phi = (1 - theta) p, and plain
// Neumann mirrors for phi put a dp/dn = 0 layer of weight 1 - theta into the momentum balance at
// the walls. Giving phi's mirrors (1 - theta) of p^n's wall closure removes it: theta = 1 is the
// same step bit for bit, and on the 2D cases the fixed point then stops depending on theta.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "frozen_cases.hpp"
#include "pamg/error.hpp"

namespace flow = pamg::mps::flow;
using frozen_cases::Couette;
using frozen_cases::StirredBox;

namespace {
// The fixed point (I - J) s = c of a case's frozen step, by a dense LU.
template <class Case>
Eigen::VectorXd fixed_point(const Case& c, double* largest = nullptr) {
  const auto [J, k] = frozen_cases::jacobian(c);
  if (largest) *largest = J.eigenvalues().cwiseAbs().maxCoeff();
  return (Eigen::MatrixXd::Identity(J.rows(), J.cols()) - J).partialPivLu().solve(k);
}
}  // namespace

// theta = 1: (1 - theta) p^n's closure is zero, so the step is the same bit for bit.
TEST(ConsistentIncrement, ThetaOneIsTheSameStep) {
  StirredBox box(8, 1.6);
  std::vector<double> s0(box.weight.size());
  for (std::size_t i = 0; i < s0.size(); ++i) s0[i] = std::sin(0.37 * static_cast<double>(i));
  std::vector<std::vector<double>> after;
  for (bool consistent : {false, true}) {
    box.fp.consistent_increment = consistent;
    auto s = box.solver();
    flow::set_frozen_state<2>(s, box.x, s0);
    flow::frozen_step<2>(s, box.x);
    flow::frozen_step<2>(s, box.x);
    after.push_back(flow::frozen_state<2>(s));
  }
  EXPECT_EQ(after[0], after[1]);
}

// Couette flow (exact u_theta = A r + B / r, its pressure not constant): the consistent
// increment's fixed point at theta = 0.9 and 0.5 is as accurate as the Neumann one's (within 1 %)
// and than theta = 1's (whose fixed point carries the annulus' pressure mode, |lambda| 1.42, so it
// is no reference for the others). Measured: 3.100e-2 / 3.081e-2 against 3.102e-2 / 3.091e-2
// (Neumann) and 3.452e-2 (theta = 1): the closure moves this smooth case by < 0.5 %.
TEST(ConsistentIncrement, CouetteAccuracyIsKept) {
  const double e_ref = Couette(20, 1.6, 1.0).error(fixed_point(Couette(20, 1.6, 1.0)));
  for (double theta : {0.9, 0.5}) {
    double err[2], largest[2];
    for (int consistent = 0; consistent < 2; ++consistent) {
      Couette cf(20, 1.6, theta);
      cf.fp.consistent_increment = consistent;
      err[consistent] = cf.error(fixed_point(cf, &largest[consistent]));
      std::printf("couette, theta %.1f, %s increment mirrors: rms |u - exact| / (omega r1) %.4e (theta = 1: %.4e), "
                  "largest |eig J| %.4f\n", theta, consistent ? "consistent" : "neumann", err[consistent], e_ref,
                  largest[consistent]);
    }
    EXPECT_LT(err[1], 1.01 * err[0]) << theta;
    EXPECT_LT(err[1], e_ref) << theta;
  }
}

// The stirred box: the consistent step at theta = 0.9 keeps the plain one's damping of the
// pressure modes (no eigenvalue of J above 1) and its fixed point's swirl.
TEST(ConsistentIncrement, StirredBoxKeepsTheDamping) {
  const auto plain = frozen_cases::spectrum(0.9, 10, false);
  const auto cons = frozen_cases::spectrum(0.9, 10, true);
  const auto one = frozen_cases::spectrum(1.0, 10, false);
  std::printf("stirred box, theta 0.9: neumann %d above 1, largest %.4f, swirl %.4f; consistent %d above 1, largest "
              "%.4f, swirl %.4f; theta 1 plateau %.4f\n", plain.above, plain.largest, plain.swirl, cons.above,
              cons.largest, cons.swirl, one.plateau);
  EXPECT_EQ(cons.above, 0);
  EXPECT_LT(cons.plain_error, 1e-10);
  EXPECT_NEAR(cons.swirl, one.plateau, 0.01);
}

// The explicit stabilisation (FlowParams::pressure_stabilisation, epsilon in l0^2 / mu): theta = 1,
// the PPE's source div u* - epsilon l0^2/mu S p^n, S = L or L - D G. On the box, epsilon = 0.16
// (the damping of theta = 0.9 at dt = 1.6 l0^2/nu) in every row removes the eigenvalues above 1;
// the rows that see a wall mirror are where the modes sit, so without them ("interior") it
// does not (the broadside disk: growth 0.991, as theta = 1; docs/tank.md session 11).
TEST(ConsistentIncrement, ExplicitStabilisationOnTheStirredBox) {
  const auto one = frozen_cases::spectrum(1.0, 10, false);
  frozen_cases::BoxSpectrum r[3];
  for (int k = 0; k < 3; ++k) {
    StirredBox box(10, 1.6);
    box.fp.pressure_stabilisation = 0.16;
    box.fp.stabilisation_interior = k == 1;
    box.fp.stabilisation_difference = k == 2;
    r[k] = frozen_cases::spectrum(box);
    std::printf("stirred box, stabilisation 0.16 %s: %d above 1, largest %.4f, cond %.2e, swirl %.4f (theta 1 plateau "
                "%.4f), plain march error after 300 %.2e\n", k == 0 ? "L p, all rows" : k == 1 ? "L p, interior rows" : "(L - D G) p, all rows",
                r[k].above, r[k].largest, r[k].cond, r[k].swirl, one.plateau, r[k].plain_error);
  }
  EXPECT_EQ(r[0].above, 0);
  EXPECT_NEAR(r[0].swirl, one.plateau, 0.01);
  EXPECT_GT(r[1].above, 0);
  StirredBox bad(10, 1.6);
  bad.fp.pressure_stabilisation = -0.1;
  EXPECT_THROW(bad.solver(), pamg::Error);
}
