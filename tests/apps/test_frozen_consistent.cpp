// The frozen march at theta = 1 with the consistent source (session 15: the quasi-static run's
// quasi_static.pressure_anchor = "consistent", FlowParams::consistent_source in the frozen step).
// On the 2D stirred box (frozen_cases.hpp) the plain incremental step (theta = 1) has eigenvalues
// above 1 and I - J is ill-conditioned (~1e6), so the plain march diverges. With the consistent
// source the largest eigenvalue is smaller (1.0042 against 1.0111) but still above 1, the fixed
// point is the same, and Anderson (depth 60, on the step itself) reaches the fixed point solved
// directly from the step's Jacobian (136 steps here; the pinned step 150).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "flow/anderson.hpp"
#include "frozen_cases.hpp"

namespace flow = pamg::mps::flow;
using frozen_cases::StirredBox;

namespace {
struct Accelerated {
  int steps = 0;          // frozen steps taken (the budget when not converged)
  double error = 0.0;     // |s - s*| / |s*| in the weighted coordinates, s* from a dense LU
  double largest = 0.0;   // J's largest |eigenvalue|
  Eigen::VectorXd fixed;  // s*
};

// Anderson on the frozen step itself (not on J): from rest until its residual is below 1e-6 of
// |g(0)|, at most `budget` steps.
Accelerated accelerate(bool consistent, int budget) {
  StirredBox box(10, 1.6);
  box.fp.pressure_keep = 1.0;
  box.fp.consistent_source = consistent;
  const auto [J, c] = frozen_cases::jacobian(box);
  const auto n = J.rows();
  const Eigen::VectorXd fixed = (Eigen::MatrixXd::Identity(n, n) - J).partialPivLu().solve(c);
  Accelerated r;
  r.largest = J.eigenvalues().cwiseAbs().maxCoeff();
  r.fixed = fixed;
  auto s = box.solver();
  flow::AndersonParams ap;
  ap.depth = 60;
  flow::Anderson aa(box.weight.size(), ap, box.weight);
  std::vector<double> x(box.weight.size(), 0.0);
  double c_norm = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) c_norm += c[i] * c[i];
  c_norm = std::sqrt(c_norm);
  for (r.steps = 1; r.steps <= budget; ++r.steps) {
    flow::set_frozen_state<2>(s, box.x, x);
    flow::frozen_step<2>(s, box.x);
    x = aa.next(x, flow::frozen_state<2>(s));
    if (aa.residual() < 1e-6 * c_norm) break;
  }
  r.steps = std::min(r.steps, budget);
  double e2 = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double d = x[static_cast<std::size_t>(i)] * box.weight[static_cast<std::size_t>(i)] - fixed[i];
    e2 += d * d;
  }
  r.error = std::sqrt(e2) / fixed.norm();
  return r;
}
}  // namespace

TEST(FrozenConsistent, StirredBoxConvergesAtThetaOneWithTheConsistentSource) {
  const int budget = 300;
  const Accelerated with = accelerate(true, budget), without = accelerate(false, budget);
  std::printf("stirred box, theta = 1, Anderson depth 60: consistent source %d steps, error %.2e, largest |lambda| "
              "%.5f; particle pin %d steps, error %.2e, largest %.5f\n", with.steps, with.error, with.largest,
              without.steps, without.error, without.largest);
  EXPECT_LT(with.steps, budget);
  EXPECT_LT(with.error, 1e-3);
  EXPECT_LT(with.largest, without.largest);  // 1.0042 against 1.0111
  EXPECT_GT(with.largest, 1.0);              // what is left: the plain march still diverges
  // The shift changes the step, not its fixed point (on this box's regular lattice).
  EXPECT_LT((with.fixed - without.fixed).norm(), 1e-6 * without.fixed.norm());
}

// The table of docs/history/tank-log.md (session 15; run with --gtest_also_run_disabled_tests
// --gtest_filter='*ThetaTable*'): for theta -> 1, with and without the consistent source, the
// eigenvalue of J nearest 1, the direct fixed point's mid-gap swirl (by the rim speed) and
// |s*| / |c|, and the Anderson steps (depth 20 and 60, on J) to a residual of 1e-6 |c|.
TEST(FrozenConsistent, DISABLED_StirredBoxThetaTable) {
  std::printf("consistent,theta,eig_near_1_re,eig_near_1_im,swirl,fixed_over_c,steps_depth20,error_depth20,"
              "steps_depth60,error_depth60\n");
  for (bool consistent : {false, true})
    for (double theta : {0.99, 0.995, 0.998, 0.999, 0.9995, 0.9999, 1.0}) {
      StirredBox box(10, 1.6);
      box.fp.pressure_keep = theta;
      box.fp.consistent_source = consistent;
      const auto [J, c] = frozen_cases::jacobian(box);
      const auto n = J.rows();
      const Eigen::VectorXd fixed = (Eigen::MatrixXd::Identity(n, n) - J).partialPivLu().solve(c);
      const Eigen::VectorXcd eig = J.eigenvalues();
      Eigen::Index near = 0;
      for (Eigen::Index i = 1; i < n; ++i)
        if (std::abs(eig[i] - 1.0) < std::abs(eig[near] - 1.0)) near = i;
      std::printf("%d,%.4f,%.6f,%.6f,%.4f,%.1f", consistent, theta, eig[near].real(), eig[near].imag(),
                  frozen_cases::mid_gap_swirl(box, fixed), fixed.norm() / c.norm());
      for (int depth : {20, 60}) {
        flow::AndersonParams ap;
        ap.depth = depth;
        flow::Anderson aa(static_cast<std::size_t>(n), ap);
        std::vector<double> x(static_cast<std::size_t>(n), 0.0);
        int k = 1;
        for (; k <= 600; ++k) {
          const Eigen::VectorXd g = J * Eigen::Map<const Eigen::VectorXd>(x.data(), n) + c;
          x = aa.next(x, std::vector<double>(g.data(), g.data() + g.size()));
          if (aa.residual() < 1e-6 * c.norm()) break;
        }
        std::printf(",%d,%.2e", std::min(k, 600), (Eigen::Map<const Eigen::VectorXd>(x.data(), n) - fixed).norm() / fixed.norm());
      }
      std::printf("\n");
    }
}
