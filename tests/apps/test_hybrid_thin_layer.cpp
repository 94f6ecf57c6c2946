// The thin-layer check of the mixing study (hybrid/thin_layer.hpp, docs/mixing.md "Session 15"):
// in a straight channel the D = 0 trace of the middle streamline moves at the centre speed, and
// both walker estimators (the spread in psi of walkers from the middle, the band M) agree with
// the thin-layer model M = 1 - sqrt(1 - 4 sqrt(2 D I) / (sqrt(pi) Q)).
#include <gtest/gtest.h>

#include <cmath>

#include "hybrid/random_walk.hpp"
#include "hybrid/thin_layer.hpp"
#include "pamg/error.hpp"

namespace h = pamg::mps::hybrid;
using V = h::Vec2g;

namespace {
struct Straight {
  h::ChannelGrid grid;
  h::FlowField flow;
  h::StreamFunction psi;
  explicit Straight(double length)
      : grid(params(length), 8), flow(h::solve_flow(grid, h::FlowParams{})), psi(flow) {}
  static h::ChannelParams params(double length) {
    h::ChannelParams c;
    c.periods = 0;
    c.inlet_length = c.outlet_length = length / 2;
    return c;
  }
  double q() const { return psi(V(0.0, 1.0)) - psi(V(0.0, 0.0)); }
  h::StreamlineTrace trace(double dt) const {
    const h::TraceVelocity vel = [this](const V& x, V& u) { h::pollock_velocity(flow, x[0], x[1], u[0], u[1]); };
    const h::TraceMove move = [this](V& x, const V& d) {
      double a = x[0], b = x[1];
      h::reflect_move(grid, a, b, d[0], d[1], false);
      x = V(a, b);
    };
    return h::trace_streamline(flow, psi, vel, move, V(1e-9, 0.5), dt);
  }
};
}  // namespace

TEST(HybridThinLayer, TraceOfTheMiddleStreamlineMovesAtTheCentreSpeed) {
  const Straight s(4.0);
  const auto t = s.trace(0.01);
  ASSERT_TRUE(t.reached);
  // Pollock's u at y = 1/2 is the value of the row below the middle, in every column.
  const double uc = s.flow.u_at(s.grid.nx() / 2, s.grid.ny() / 2 - 1);
  EXPECT_NEAR(t.time, 4.0 / uc, 1e-3 * 4.0 / uc);
  EXPECT_NEAR(t.speed_sq, uc * 4.0, 1e-3 * uc * 4.0);
  EXPECT_NEAR(t.y_out, 0.5, 1e-6);
  EXPECT_NEAR(t.psi_out, t.psi_in, 1e-9);
  EXPECT_NEAR(t.length, 4.0 - 1e-9, 1e-10);  // from x = 1e-9
}

TEST(HybridThinLayer, ModelNeedsAThinLayer) {
  EXPECT_NEAR(h::thin_layer_mixing_index(1e-6, 17.0, 1.0),
              1.0 - std::sqrt(1.0 - 4.0 * std::sqrt(2e-6 * 17.0) / std::sqrt(M_PI)), 1e-15);
  EXPECT_THROW(h::thin_layer_mixing_index(1.0, 17.0, 1.0), pamg::Error);
}

TEST(HybridThinLayer, WalkersFromTheMiddleSpreadAsTwoDI) {
  const Straight s(4.0);
  const auto t = s.trace(0.01);
  const double pe = 1e4;
  const auto r = h::walker_spread(s.flow, s.psi, pe, 0.25 * s.grid.h() / 1.5, 20000, V(1e-9, 0.5));
  ASSERT_EQ(r.crossed, 20000);
  const double expect = 2.0 / pe * t.speed_sq;
  EXPECT_LT(r.var_error, 0.02 * expect);  // the test can resolve a 6 % error
  EXPECT_NEAR(r.var_psi, expect, 3.0 * r.var_error);
}

TEST(HybridThinLayer, BandWalkersMeasureTheModelsMixingIndex) {
  const Straight s(4.0);
  const auto t = s.trace(0.01);
  const double pe = 1e5;
  const double model = h::thin_layer_mixing_index(1.0 / pe, t.speed_sq, s.q());
  const auto b = h::band_mixing(s.flow, s.psi, pe, 0.25 * s.grid.h() / 1.5, 20000, 0.03, 120);
  EXPECT_LT(b.error, 0.03 * model);
  EXPECT_NEAR(b.mixing_index, model, 3.0 * b.error);
  EXPECT_THROW(h::band_mixing(s.flow, s.psi, pe, 0.01, 5, 0.03, 120), pamg::Error);
}
