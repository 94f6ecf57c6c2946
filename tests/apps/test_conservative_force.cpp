// The conservative pressure force (flow/conservative_gradient.hpp, FlowParams::pressure_force;
// docs/history/tank-log.md, session 16):
//  - on jittered boxes (2D and 3D, mirrors carrying the field's own values) it is exact for a
//    constant and a linear pressure, and its liquid pairs add no force and no moment, where
//    LSMPS's do;
//  - in the frozen step: the 2D stirred box's fixed point and damping, Couette flow's accuracy
//    against its exact solution, each beside the LSMPS step's; a free surface is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "flow/conservative_gradient.hpp"
#include "frozen_cases.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/lsmps.hpp"
#include "pamg/particles/mirrors.hpp"

namespace flow = pamg::mps::flow;
namespace pp = pamg::particles;

namespace {

template <int D>
struct JitteredBox {
  std::vector<pp::Vec<D>> x, all;
  pp::NeighborList nbr;
  pp::LsmpsCoefficients<D> c;
  flow::ConservativeGradient<D> g;
  double l0 = 0.0;
  pamg::index_t n = 0;
  explicit JitteredBox(int m, double jitter, bool two_level = true) {
    l0 = 1.0 / m;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> d(-jitter * l0, jitter * l0);
    const int cells = D == 2 ? m * m : m * m * m;
    for (int k = 0; k < cells; ++k) {
      pp::Vec<D> p;
      int rest = k;
      for (int a = 0; a < D; ++a, rest /= m) p[a] = (rest % m + 0.5) * l0 + d(rng);
      x.push_back(p);
    }
    n = static_cast<pamg::index_t>(x.size());
    pp::Walls<D> walls;
    pp::add_box<D>(walls, pp::Box<D>{pp::Vec<D>::Zero(), pp::Vec<D>::Ones()}, true);
    const double re = 3.1 * l0;
    pp::MirrorWalls<D> mw(walls, re);
    const auto mirrors = mw.generate(x);
    pp::NeighborSearch<D> search(re);
    mw.neighbors(x, mirrors, search, all, nbr);
    std::vector<pp::Role> roles(all.size(), pp::Role::image);
    std::fill(roles.begin(), roles.begin() + n, pp::Role::unknown);
    pp::LsmpsParams lp;
    lp.re = re;
    lp.ill_conditioned = pp::IllConditioned::pseudo_inverse;
    c = pp::lsmps_coefficients<D>(all, nbr, lp, roles);
    g = flow::conservative_gradient<D>(nbr, all, n, c.gradient, re, l0, two_level);
  }
  // The largest |G p - exact| over the liquid, by |exact|'s scale `scale`, with the mirrors
  // carrying the field's own values (no wall closure in the way).
  template <class F, class Grad>
  std::pair<double, double> errors(F f, Grad grad, double scale) const {
    std::vector<double> p(all.size());
    for (std::size_t i = 0; i < all.size(); ++i) p[i] = f(all[i]);
    std::vector<pp::Vec<D>> a(all.size()), b(all.size());
    flow::apply_conservative_gradient<D>(nbr, g, n, p, a);
    pp::lsmps_gradient<D>(nbr, c, p, b);
    double ea = 0.0, eb = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      ea = std::max(ea, (a[i] - grad(x[i])).norm() / scale);
      eb = std::max(eb, (b[i] - grad(x[i])).norm() / scale);
    }
    return {ea, eb};
  }
  // The liquid pairs' force and moment (about the box's centre) on the liquid: sum_i of the
  // liquid-neighbour terms of -G p, conservative and LSMPS, by the sum of their magnitudes.
  template <class F>
  std::pair<double, double> pair_moment(F f, double* force) const {
    std::vector<double> p(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) p[i] = f(x[i]);
    pp::Vec<D> fa = pp::Vec<D>::Zero();
    double ma = 0.0, mb = 0.0, size_a = 0.0, size_b = 0.0;
    const pp::Vec<D> centre = pp::Vec<D>::Constant(0.5);
    const auto cross = [](const pp::Vec<D>& r, const pp::Vec<D>& v) { return r[0] * v[1] - r[1] * v[0]; };  // about z
    for (pamg::index_t i = 0; i < n; ++i)
      for (auto q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
        const auto j = static_cast<std::size_t>(nbr.col[static_cast<std::size_t>(q)]);
        if (j >= x.size()) continue;
        const auto si = static_cast<std::size_t>(i);
        const pp::Vec<D> ta = -(p[j] + p[si]) * g.pair[static_cast<std::size_t>(q)];
        const pp::Vec<D> tb = -(p[j] - p[si]) * c.gradient[static_cast<std::size_t>(q)];
        fa += ta;
        ma += cross(x[si] - centre, ta);
        mb += cross(x[si] - centre, tb);
        size_a += ta.norm();
        size_b += tb.norm();
      }
    *force = fa.norm() / size_a;
    return {std::abs(ma) / size_a, std::abs(mb) / size_b};
  }
};

template <int D>
void check_box(int m) {
  const JitteredBox<D> box(m, 0.25);
  pp::Vec<D> k;
  for (int a = 0; a < D; ++a) k[a] = 2.0 - 3.0 * a;
  const auto constant = box.errors([](const pp::Vec<D>&) { return 7.0; },
                                   [](const pp::Vec<D>&) { return pp::Vec<D>::Zero(); }, 7.0 / box.l0);
  const auto linear = box.errors([&](const pp::Vec<D>& y) { return 5.0 + k.dot(y); },
                                 [&](const pp::Vec<D>&) { return k; }, k.norm());
  const auto quad = [](const pp::Vec<D>& y) {
    return std::sin(3.0 * y[0]) * std::cos(2.0 * y[1]) + y[D - 1] * y[D - 1];
  };
  const auto quad_grad = [](const pp::Vec<D>& y) {
    pp::Vec<D> gr = pp::Vec<D>::Zero();
    gr[0] = 3.0 * std::cos(3.0 * y[0]) * std::cos(2.0 * y[1]);
    gr[1] = -2.0 * std::sin(3.0 * y[0]) * std::sin(2.0 * y[1]);
    gr[D - 1] += 2.0 * y[D - 1];
    return gr;
  };
  const auto smooth = box.errors(quad, quad_grad, 3.0);
  double force = 0.0;
  const auto moment = box.pair_moment(quad, &force);
  std::printf("%dD jittered box, %d per side: %lld pairs, %lld wall terms, %lld one-sided, %d CG iterations, residual "
              "%.1e, correction %.3f of a0; max error / scale: constant %.1e (lsmps %.1e), linear %.1e (lsmps %.1e), "
              "smooth %.2e (lsmps %.2e); liquid pairs: force %.1e, moment %.1e (lsmps %.2e)\n", D, m, box.g.pairs,
              box.g.wall_terms, box.g.one_sided, box.g.iterations, box.g.residual, box.g.correction, constant.first,
              constant.second, linear.first, linear.second, smooth.first, smooth.second, force, moment.first,
              moment.second);
  EXPECT_LT(box.g.residual, 1e-8);
  EXPECT_LT(constant.first, 1e-8);
  EXPECT_LT(linear.first, 1e-8);
  EXPECT_LT(smooth.first, 0.2);  // first order: a smooth field's error falls with l0 (printed beside LSMPS's)
  EXPECT_LT(force, 1e-13);
  EXPECT_LT(moment.first, 1e-13);
  EXPECT_GT(moment.second, 1e-4);  // LSMPS's pairs do make a moment
}

}  // namespace

TEST(ConservativeForce, ExactForALinearPressureAndItsPairsCancel2D) { check_box<2>(14); }
TEST(ConservativeForce, ExactForALinearPressureAndItsPairsCancel3D) { check_box<3>(7); }

// The weights' solve (session 16, weights16): block-Jacobi alone needs iterations that grow with
// the layout's width (smooth multipliers of fourth-order energy); with the aggregates' coarse solve
// (flow/conservative_preconditioner.hpp) the same conditions are met to the same tolerance in
// fewer (on this 10^3 box 209 against 314, 27 aggregates; on the tank 389 against 912 at 8.6x10^3,
// 651 against 2954 at 3.0x10^4), and the weights are the same to the solve's tolerance.
TEST(ConservativeForce, TwoLevelMeetsTheSameConditionsInFewerIterations) {
  const JitteredBox<3> jacobi(10, 0.25, false), two_level(10, 0.25, true);
  double diff = 0.0, scale = 0.0;
  for (std::size_t q = 0; q < jacobi.g.pair.size(); ++q) {
    diff = std::max(diff, (jacobi.g.pair[q] - two_level.g.pair[q]).norm());
    scale = std::max(scale, jacobi.g.pair[q].norm());
  }
  std::printf("3D jittered box, 10 per side: block-Jacobi %d iterations (conditions %.1e), two-level %d (%.1e, %d "
              "aggregates); largest weight difference %.1e of the largest weight\n", jacobi.g.iterations,
              jacobi.g.residual, two_level.g.iterations, two_level.g.residual, two_level.g.aggregates, diff / scale);
  EXPECT_LT(two_level.g.residual, 1e-8);
  EXPECT_LT(jacobi.g.residual, 1e-8);
  EXPECT_LT(10 * two_level.g.iterations, 8 * jacobi.g.iterations);
  EXPECT_LT(diff, 1e-8 * scale);
  EXPECT_GT(two_level.g.aggregates, 0);
  EXPECT_EQ(jacobi.g.aggregates, 0);
}

TEST(ConservativeForce, NamesAreReadAndAFreeSurfaceIsRefused) {
  EXPECT_EQ(flow::pressure_force_from("lsmps", "k"), flow::PressureForce::lsmps);
  EXPECT_EQ(flow::pressure_force_from("conservative", "k"), flow::PressureForce::conservative);
  try {
    flow::pressure_force_from("symmetric", "quasi_static.pressure_force");
    ADD_FAILURE() << "accepted";
  } catch (const pamg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("quasi_static.pressure_force"), std::string::npos) << e.what();
  }
  frozen_cases::StirredBox box(8, 1.6);
  box.fp.pressure_force = flow::PressureForce::conservative;
  box.fp.free_surface = true;
  EXPECT_THROW(box.solver(), pamg::Error);
}

namespace {
template <class Case>
Eigen::VectorXd fixed_point(const Case& c, double* largest) {
  const auto [J, k] = frozen_cases::jacobian(c);
  *largest = J.eigenvalues().cwiseAbs().maxCoeff();
  return (Eigen::MatrixXd::Identity(J.rows(), J.cols()) - J).partialPivLu().solve(k);
}
}  // namespace

// Couette flow between 48-gons (exact u_theta = A r + B / r) and the stirred box, at theta 0.9
// and 0.99: the conservative step's fixed point beside the LSMPS step's (printed). Measured: the
// box's march damped (largest |lambda| 0.9091 / 0.9996 against LSMPS's 0.9105 / 1.0010), the same
// swirl within 1 %; Couette flow's error 3.03e-2 / 3.18e-2 against 3.10e-2 / 1.70e-1, its annulus'
// pressure mode (above 1 in both steps) weaker (1.047 / 1.139 against 1.314 / 1.412).
TEST(ConservativeForce, FrozenStepFixedPointsBesideLsmps) {
  for (double theta : {0.9, 0.99}) {
    double err[2], lam[2], swirl[2], lam_box[2];
    for (int k = 0; k < 2; ++k) {
      const auto force = k ? flow::PressureForce::conservative : flow::PressureForce::lsmps;
      frozen_cases::Couette cf(20, 1.6, theta);
      cf.fp.pressure_force = force;
      err[k] = cf.error(fixed_point(cf, &lam[k]));
      frozen_cases::StirredBox box(10, 1.6);
      box.fp.pressure_keep = theta;
      box.fp.pressure_force = force;
      swirl[k] = frozen_cases::mid_gap_swirl(box, fixed_point(box, &lam_box[k]));
    }
    std::printf("theta %.2f: couette rms |u - exact| / (omega r1) lsmps %.4e conservative %.4e (largest |eig J| "
                "%.4f / %.4f); stirred box mid-gap swirl lsmps %.4f conservative %.4f (largest %.4f / %.4f)\n", theta,
                err[0], err[1], lam[0], lam[1], swirl[0], swirl[1], lam_box[0], lam_box[1]);
    EXPECT_LT(err[1], 1.05 * err[0]) << theta;
    EXPECT_LT(lam[1], lam[0]) << theta;
    EXPECT_LT(lam_box[1], 1.0) << theta;
    EXPECT_LT(std::abs(swirl[1] - swirl[0]), 0.02 * swirl[0]) << theta;
  }
}

// The weights are made once per frozen layout: the first step solves for them, the next frozen
// step reuses them (the same positions and walls), and walls_moved() makes them again.
TEST(ConservativeForce, WeightsAreReusedOnAFrozenLayoutOnly) {
  frozen_cases::StirredBox box(8, 1.6);
  box.fp.pressure_keep = 0.9;
  box.fp.pressure_force = flow::PressureForce::conservative;
  auto s = box.solver();
  EXPECT_GT(flow::frozen_step<2>(s, box.x).step.conservative_iterations, 0);
  const auto first = s.conservative_weights().pair;
  EXPECT_EQ(flow::frozen_step<2>(s, box.x).step.conservative_iterations, 0);
  s.walls_moved();
  EXPECT_GT(flow::frozen_step<2>(s, box.x).step.conservative_iterations, 0);
  ASSERT_EQ(s.conservative_weights().pair.size(), first.size());
  for (std::size_t q = 0; q < first.size(); ++q) EXPECT_EQ(s.conservative_weights().pair[q], first[q]) << q;
  // A plain (non-frozen) step moves the particles: the next step makes them again.
  box.fp.incremental = false;
  auto moving = box.solver();
  EXPECT_GT(moving.step().conservative_iterations, 0);
  EXPECT_GT(moving.step().conservative_iterations, 0);
}
