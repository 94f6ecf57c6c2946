// The hybrid's graded particles (hybrid/graded.hpp): the inlet lanes, the per-radius search,
// the shift that keeps a graded layout, and the LSMPS diffusion of a step on a graded layout
// against the error function.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "hybrid/graded.hpp"
#include "hybrid/particle_ops.hpp"
#include "hybrid/particle_solver.hpp"
#include "hybrid/random_walk.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/neighbors.hpp"
#include "pamg/particles/shifting.hpp"

namespace h = pamg::mps::hybrid;
namespace pp = pamg::particles;
using h::Vec2;

namespace {
// A layout graded across x: columns at the lane positions of inlet_lanes over [0, len] (fine
// around len/2), each column a row of points at the column's spacing in y over [0, 1).
void graded_columns(double len, double l_max, double l_min, double band, double grading,
                    std::vector<Vec2>& x, std::vector<double>& l) {
  for (const auto& ln : h::inlet_lanes(len, l_max, l_min, band, grading)) {
    const int n = static_cast<int>(std::lround(1.0 / ln.l));
    for (int k = 0; k < n; ++k) {
      x.emplace_back(ln.y, (k + 0.5) / n);
      l.push_back(ln.l);
    }
  }
}
}  // namespace

TEST(HybridGraded, LanesAreUniformWithoutAFineSpacing) {
  const auto lanes = h::inlet_lanes(1.0, 1.0 / 16, 1.0 / 16, 0.1, 1.25);
  ASSERT_EQ(lanes.size(), 16u);
  for (int m = 0; m < 16; ++m) {
    EXPECT_EQ(lanes[m].y, (m + 0.5) / 16);
    EXPECT_EQ(lanes[m].l, 1.0 / 16);
  }
}

TEST(HybridGraded, LanesTileTheInletFineAroundTheMiddle) {
  const double w = 1.0, lmax = 1.0 / 16, lmin = 1.0 / 160, band = 0.03;
  const auto lanes = h::inlet_lanes(w, lmax, lmin, band, 1.25);
  ASSERT_GT(lanes.size(), 20u);
  double edge = 0.0;
  for (std::size_t m = 0; m < lanes.size(); ++m) {
    // Each lane [y - l/2, y + l/2] starts where the last ended: they tile [0, w].
    EXPECT_NEAR(lanes[m].y - 0.5 * lanes[m].l, edge, 1e-12);
    edge = lanes[m].y + 0.5 * lanes[m].l;
    // Symmetric about the middle.
    const auto& mirror = lanes[lanes.size() - 1 - m];
    EXPECT_NEAR(mirror.y, w - lanes[m].y, 1e-12);
    EXPECT_NEAR(mirror.l, lanes[m].l, 1e-12);
    if (std::abs(lanes[m].y - 0.5 * w) < band) {
      EXPECT_NEAR(lanes[m].l, lmin, 1e-12);
    }
    EXPECT_GE(lanes[m].l, lmin * (1 - 1e-12));
    EXPECT_LE(lanes[m].l, 1.5 * lmax);
    if (m > 0) {
      const double ratio = std::max(lanes[m].l / lanes[m - 1].l, lanes[m - 1].l / lanes[m].l);
      EXPECT_LE(ratio, 1.25 * 1.25 + 1e-9) << "lane " << m;
    }
  }
  EXPECT_NEAR(edge, w, 1e-12);
  EXPECT_THROW(h::inlet_lanes(w, lmax, lmin, band, 1.0), pamg::Error);
}

TEST(HybridGraded, SearchFindsEachParticlesOwnRadius) {
  std::vector<Vec2> x;
  std::vector<double> l;
  graded_columns(2.0, 0.1, 0.0125, 0.1, 1.3, x, l);
  std::vector<double> radius(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) radius[i] = 3.1 * l[i];
  const std::size_t rows = x.size() - 5;  // the last few get empty rows, as mirrors do
  h::GradedSearch search;
  const auto nbr = search.build(x, radius, rows);
  ASSERT_EQ(nbr.rows, static_cast<pamg::index_t>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::vector<pamg::index_t> brute;
    if (i < rows)
      for (std::size_t j = 0; j < x.size(); ++j)
        if (j != i && (x[j] - x[i]).norm() < radius[i]) brute.push_back(static_cast<pamg::index_t>(j));
    const auto got = nbr.of(static_cast<pamg::index_t>(i));
    ASSERT_EQ(std::vector<pamg::index_t>(got.begin(), got.end()), brute) << "particle " << i;
  }
  // A second build on the same object (the cells reused) moved by a fraction of a cell finds
  // the same pairs as brute force, and a radius that is not positive is an error.
  for (auto& p : x) p += Vec2(0.003, -0.002);
  const auto again = search.build(x, radius, rows);
  for (std::size_t i = 0; i < rows; ++i) {
    std::size_t brute = 0;
    for (std::size_t j = 0; j < x.size(); ++j) brute += (j != i && (x[j] - x[i]).norm() < radius[i]) ? 1 : 0;
    ASSERT_EQ(again.of(static_cast<pamg::index_t>(i)).size(), brute) << "particle " << i;
  }
  radius[3] = 0.0;
  EXPECT_THROW(search.build(x, radius, rows), pamg::Error);
}

TEST(HybridGraded, WeightedShiftKeepsAGradedLayout) {
  // On the graded columns (spacing 0.1 to 0.0125 and back), Xu's shift drives the fine
  // particles towards the coarse ones; weighted by (l_j / l_i)^2 it nearly vanishes.
  std::vector<Vec2> x;
  std::vector<double> l;
  graded_columns(2.0, 0.1, 0.0125, 0.1, 1.3, x, l);
  std::vector<double> radius(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) radius[i] = 3.1 * l[i];
  h::GradedSearch search;
  const auto nbr = search.build(x, radius, x.size());
  pp::XuShiftParams sp;
  sp.beta = 0.01;
  sp.u_max = 1.0;
  sp.dt = 0.01;
  const auto plain = pp::shift_xu<2>(x, nbr, sp);
  sp.spacing = l;
  const auto weighted = pp::shift_xu<2>(x, nbr, sp);
  // The x shift in units of each particle's spacing, over the particles away from the ends
  // (whose neighbourhoods are cut) and the y ends.
  double plain_sq = 0, weighted_sq = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i][0] < 0.4 || x[i][0] > 1.6 || x[i][1] < 3.1 * l[i] || x[i][1] > 1 - 3.1 * l[i]) continue;
    plain_sq += std::pow(plain[i][0] / l[i], 2);
    weighted_sq += std::pow(weighted[i][0] / l[i], 2);
    ++n;
  }
  ASSERT_GT(n, 100);
  std::printf("graded columns: RMS x shift / l, Xu %.3e, weighted %.3e\n", std::sqrt(plain_sq / n),
              std::sqrt(weighted_sq / n));
  EXPECT_LT(std::sqrt(weighted_sq), 0.25 * std::sqrt(plain_sq));
}

TEST(HybridGraded, StepDiffusionMatchesErrorFunctionOnAGradedLayout) {
  // The step c = 1 for x > 1 in [0, 2] x [0, 1] at rest, on columns of spacing 0.0125 within
  // 0.15 of the step, growing by 1.25 a column to 0.05: LSMPS type A with each particle's own
  // radius 3.1 l, mirror walls at y = 0 and 1, explicit (D dt / l_min^2 = 0.04).
  const double D = 0.01, t = 0.5, lmin = 0.0125, lmax = 0.05;
  std::vector<Vec2> x;
  std::vector<double> l;
  graded_columns(2.0, lmax, lmin, 0.15, 1.25, x, l);
  const double reach = 3.1 * lmax;
  auto exact = [&](double xx, double tt) {
    return tt <= 0 ? (xx > 1.0 ? 1.0 : 0.0) : 0.5 * (1 + std::erf((xx - 1.0) / (2 * std::sqrt(D * tt))));
  };
  std::vector<pp::Role> roles(x.size());
  std::vector<double> c(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    roles[i] = (x[i][0] < reach || x[i][0] > 2.0 - reach) ? pp::Role::dirichlet : pp::Role::unknown;
    c[i] = exact(x[i][0], 0.0);
  }
  h::ChannelParams cp;
  cp.periods = 0;
  cp.inlet_length = 1.0;
  cp.outlet_length = 1.0;
  const h::ChannelGrid g(cp, 8);
  const auto ms = h::mirror_walls(g, x, roles, reach);
  std::vector<double> radius(ms.x.size());
  for (std::size_t i = 0; i < ms.x.size(); ++i)
    radius[i] = 3.1 * l[i < x.size() ? i : static_cast<std::size_t>(ms.image_of[i])];
  h::GradedSearch search;
  const auto nbr = h::line_of_sight(g, ms, search.build(ms.x, radius, x.size()));
  const int steps = static_cast<int>(std::ceil(t * D / (0.04 * lmin * lmin)));
  h::LsmpsDiffusion diff(D, lmin, 3.1, 0.05, "pa-amg", 1e-12);
  h::DiffusionStats st;
  for (int s = 0; s < steps; ++s) diff.step(ms, nbr, t / steps, c, st, nullptr, radius);
  EXPECT_FALSE(st.implicit);
  EXPECT_EQ(st.fallbacks, 0);
  double rms = 0, mx = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (roles[i] != pp::Role::unknown) continue;
    const double e = c[i] - exact(x[i][0], t);
    rms += e * e;
    mx = std::max(mx, std::abs(e));
    ++n;
  }
  rms = std::sqrt(rms / n);
  std::printf("graded step diffusion: %zu particles, %d steps, rms %.2e, max %.2e\n", x.size(), steps, rms, mx);
  // The uniform test (l0 = 0.025 everywhere) holds rms < 4e-3, max < 1.5e-2.
  EXPECT_LT(rms, 4e-3);
  EXPECT_LT(mx, 1.5e-2);
}

TEST(HybridGraded, StartingLatticeCoversTheChannelOnce) {
  // The starting particles of a straight channel at their target spacings: in the fine band
  // and along the walls (where the target is one level) the lattice covers the area once (the
  // count is area / l^2: no double cover by two levels). In the grading between them each
  // level's band is a lane or two wide, so its lattice rows are quantised: the total area of
  // l^2 is over by about 10 % there (measured 2.22 for 2); those particles leave the channel
  // within a transit, before the sampling starts.
  h::ChannelParams cp;
  cp.periods = 0;
  cp.inlet_length = 1.0;
  cp.outlet_length = 1.0;
  const h::ChannelGrid g(cp, 8);
  const auto flow = h::solve_flow(g, h::FlowParams{});
  const h::StreamFunction psi(flow);
  // psi rises across the inlet from 0 to the grid's flow rate, and is constant along the wall.
  double q = 0.0;
  for (int j = 0; j < g.inlet_rows(); ++j) q += flow.u_at(0, j) * g.h();
  EXPECT_NEAR(psi(Vec2(0.0, 1.0)), q, 1e-12);
  EXPECT_NEAR(psi(Vec2(1.3, 1.0)), q, 1e-9);
  EXPECT_NEAR(psi(Vec2(1.3, 0.0)), 0.0, 1e-9);
  const double lmax = 1.0 / 16, lmin = 1.0 / 64;
  const auto lanes = h::inlet_lanes(1.0, lmax, lmin, 0.05, 1.25);
  const h::LaneSpacing spacing(lanes, psi);
  std::vector<Vec2> x;
  std::vector<double> l;
  h::graded_lattice(g, spacing, psi, lmax, lmin, g.length(), x, l);
  int fine = 0, wall = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::abs(x[i][1] - 0.5) < 0.04) {
      ++fine;
      EXPECT_NEAR(l[i], lmin, 1e-12);
    }
    if (x[i][1] < 0.125) ++wall;
  }
  EXPECT_EQ(fine, 6 * 128);  // the rows (b + 1/2) / 64, b = 29..34, within 0.04 of the middle, 2 long
  EXPECT_EQ(wall, 2 * 32);   // the rows (b + 1/2) / 16 below 0.125
  EXPECT_NEAR(spacing.at(psi(Vec2(1.0, 0.5))), lmin, 1e-12);
  EXPECT_NEAR(spacing.at(psi(Vec2(1.0, 0.02))), lanes.front().l, 1e-12);
}

TEST(HybridGraded, ShiftAlongTheFlowKeepsOnlyTheParallelPart) {
  std::vector<Vec2> d{Vec2(1.0, 2.0), Vec2(-3.0, 0.5), Vec2(0.2, 0.2)};
  const std::vector<Vec2> u{Vec2(2.0, 0.0), Vec2(1.0, 1.0), Vec2(0.0, 0.0)};
  h::project_on_flow(d, u);
  EXPECT_NEAR(d[0][0], 1.0, 1e-15);
  EXPECT_NEAR(d[0][1], 0.0, 1e-15);
  EXPECT_NEAR(d[1][0], -1.25, 1e-15);  // (d . u) / |u|^2 u = -2.5 / 2 (1, 1)
  EXPECT_NEAR(d[1][1], -1.25, 1e-15);
  EXPECT_EQ(d[2], Vec2::Zero());      // no flow: no shift
  std::vector<Vec2> half{Vec2(1.0, 2.0)};
  h::project_on_flow(half, u, 0.5);  // a half of the cross-flow part kept
  EXPECT_NEAR(half[0][0], 1.0, 1e-15);
  EXPECT_NEAR(half[0][1], 1.0, 1e-15);
  std::vector<Vec2> more(4, Vec2(1.0, 1.0));
  EXPECT_THROW(h::project_on_flow(more, u), pamg::Error);
}

TEST(HybridGraded, CrossFlowShiftIsWeightedByTheDistanceFromTheLayer) {
  // The flow along x: the cross-flow part is d_y. Inside the layer (c = 0.5) keep_across of it,
  // outside (c = 0, 1) keep_far, at c = 0.25 the blend with w = (1 - 4 c (1 - c))^2 = 1/16.
  std::vector<Vec2> d(4, Vec2(1.0, 2.0));
  const std::vector<Vec2> u(4, Vec2(3.0, 0.0));
  const std::vector<double> c{0.5, 0.0, 1.0, 0.25};
  h::project_on_flow(d, u, c, 0.0, 1.0);
  for (const auto& di : d) EXPECT_NEAR(di[0], 1.0, 1e-15);
  EXPECT_NEAR(d[0][1], 0.0, 1e-15);
  EXPECT_NEAR(d[1][1], 2.0, 1e-15);
  EXPECT_NEAR(d[2][1], 2.0, 1e-15);
  EXPECT_NEAR(d[3][1], 2.0 / 16.0, 1e-15);
  std::vector<Vec2> more(5, Vec2(1.0, 1.0));
  EXPECT_THROW(h::project_on_flow(more, u, c, 0.0, 1.0), pamg::Error);
}

TEST(HybridGraded, ShiftAlongTheFlowLeavesTheStraightChannelsLayer) {
  // Graded lanes (w/32 around the middle, w/8 beyond) in a straight channel, Pe 1e4: shifted
  // along the flow (horizontal here) no particle crosses the layer, so the shift's
  // concentration correction is nil and M is the unshifted run's; the unprojected weighted
  // shift moves particles across it and lowers M.
  h::ChannelParams cp;
  cp.periods = 0;
  cp.inlet_length = 1.5;
  cp.outlet_length = 1.5;
  const h::ChannelGrid g(cp, 8);
  const auto flow = h::solve_flow(g, h::FlowParams{});
  h::HybridRunParams p;
  p.peclet = 1e4;
  p.hybrid.particles_per_width = 8;
  p.hybrid.fine_particles_per_width = 32;
  p.hybrid.flow_throughs = 1.0;
  p.hybrid.sample_throughs = 0.3;
  p.hybrid.shift_along_flow = true;
  const auto along = h::run_hybrid(flow, p);
  p.hybrid.shift_along_flow = false;
  const auto across = h::run_hybrid(flow, p);
  p.hybrid.shift_beta = 0.0;
  const auto still = h::run_hybrid(flow, p);
  std::printf("straight graded: M along %.5f, weighted %.5f, unshifted %.5f; shift/diffusion %.2e, %.2e\n",
              along.measures.mixing_index, across.measures.mixing_index,
              still.measures.mixing_index, along.shift_to_diffusion, across.shift_to_diffusion);
  EXPECT_GT(along.shift_rms, 0.0);
  EXPECT_LT(std::abs(along.shift_to_diffusion), 1e-3);  // measured -8.8e-5 (the axial gradient)
  EXPECT_NEAR(along.measures.mixing_index, still.measures.mixing_index,
              0.005 * still.measures.mixing_index);  // measured +0.25 %
  EXPECT_LT(across.measures.mixing_index, 0.97 * still.measures.mixing_index);  // measured -8.5 %
}

TEST(HybridGraded, LaneStartKeepsEveryParticleOnItsLane) {
  // The lane-keeping start in a serpentine (the flow's turns squeeze and bend the lanes): each
  // particle sits on its lane's streamline (psi of the MAC flow, bilinear, within an eighth of
  // the psi between two lanes away from the walls, where the graded lanes are, and within 0.6
  // for the wall lanes at the turns' corners, the MLS velocity and the bilinear psi differing
  // most there) and a lane's neighbours are one emission
  // interval l / u_in apart in time (the along-lane spacing is |u| l / u_in). The lattice start
  // of the same lanes does neither: in the grading half of its points (measured 54 %) lie between lanes
  // (docs/mixing.md, "Pe 1e6: a lane-keeping start": the lattice start went unstable at Pe 1e6
  // with the shift along the flow only).
  h::ChannelParams cp;
  cp.periods = 1;
  cp.amplitude = 2.0;
  cp.inlet_length = 1.0;
  cp.outlet_length = 1.0;
  const h::ChannelGrid g(cp, 8);
  const auto flow = h::solve_flow(g, h::FlowParams{});
  const h::StreamFunction psi(flow);
  const h::MlsGridVelocity vel(flow);
  const double lmax = 1.0 / 16, lmin = 1.0 / 48, w = 1.0, L = g.length();
  const auto lanes = h::inlet_lanes(w, lmax, lmin, 0.05, 1.25);
  std::vector<double> lane_u, first, lane_psi;
  for (const auto& ln : lanes) {
    lane_u.push_back(h::inlet_velocity(flow.inlet, ln.y, w));
    first.push_back(0.5 * ln.l - 0.25);
    lane_psi.push_back(psi(Vec2(0.0, ln.y)));
  }
  auto move = [&](Vec2& q, const Vec2& d) {
    if (q[0] < 0.0 || q[0] >= L) { q += d; return; }
    double a = q[0], b = q[1];
    h::reflect_move(g, a, b, d[0], d[1], false);
    q = Vec2(a, b);
  };
  const double dt = 0.25 * (1.0 / 8) / vel.max_speed();
  std::vector<Vec2> x;
  std::vector<double> l;
  std::vector<int> lane_of;
  h::lane_start(lanes, lane_u, first, L, dt,
                [&](std::span<const Vec2> q, std::span<Vec2> u) { vel(q, u); }, move, x, l, lane_of);
  ASSERT_EQ(x.size(), l.size());
  ASSERT_EQ(x.size(), lane_of.size());
  auto dpsi = [&](int m) {  // psi between lane m and its nearer neighbour
    double d = 1e300;
    if (m > 0) d = std::min(d, lane_psi[m] - lane_psi[m - 1]);
    if (m + 1 < static_cast<int>(lanes.size())) d = std::min(d, lane_psi[m + 1] - lane_psi[m]);
    return d;
  };
  double worst_psi = 0.0, worst_wall = 0.0, worst_time = 0.0;
  std::size_t in_channel = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const int m = lane_of[i];
    EXPECT_EQ(l[i], lanes[m].l);
    if (x[i][0] < 0.0 || x[i][0] >= L) continue;
    ++in_channel;
    const double e = std::abs(psi(x[i]) - lane_psi[m]) / dpsi(m);
    if (std::abs(lanes[m].y - 0.5) < 0.3) worst_psi = std::max(worst_psi, e);
    worst_wall = std::max(worst_wall, e);
    if (i > 0 && lane_of[i - 1] == m) {  // the lane's previous particle: one interval upstream
      std::array<Vec2, 2> q{x[i - 1], x[i]}, u;
      vel(q, u);
      const double dt_pair = (x[i] - x[i - 1]).norm() / (0.5 * (u[0].norm() + u[1].norm()));
      worst_time = std::max(worst_time, std::abs(dt_pair * lane_u[m] / lanes[m].l - 1.0));
    }
  }
  EXPECT_GT(in_channel, 5000u);
  EXPECT_LT(worst_psi, 0.12);   // measured 0.116 (the lanes within 0.3 of the middle)
  EXPECT_LT(worst_wall, 0.6);   // measured 0.575: the wall lanes at the turns' corners
  EXPECT_LT(worst_time, 0.05);
  // The lattice start: the share of its channel points more than a quarter of the lane
  // distance (in psi) from every lane.
  const h::LaneSpacing spacing(lanes, psi);
  std::vector<Vec2> xl;
  std::vector<double> ll;
  h::graded_lattice(g, spacing, psi, lmax, lmin, L, xl, ll);
  std::size_t off = 0, graded = 0;
  for (std::size_t i = 0; i < xl.size(); ++i) {
    if (ll[i] < 1.01 * lmin || ll[i] > 0.99 * lmax) continue;  // the grading only
    ++graded;
    const double p = psi(xl[i]);
    const auto k = std::min<std::size_t>(
        std::lower_bound(lane_psi.begin(), lane_psi.end(), p) - lane_psi.begin(), lanes.size() - 1);
    double best = 1e300;
    for (std::size_t m = (k > 0 ? k - 1 : 0); m <= k; ++m)
      best = std::min(best, std::abs(p - lane_psi[m]) / dpsi(static_cast<int>(m)));
    off += best > 0.25 ? 1 : 0;
  }
  ASSERT_GT(graded, 100u);
  std::printf("lane start: worst psi %.3f (wall lanes %.3f), time %.4f; lattice off-lane %zu of %zu\n",
              worst_psi, worst_wall, worst_time, off, graded);
  EXPECT_GT(static_cast<double>(off) / graded, 0.3) << off << " of " << graded;
}
