// The grid and Monte Carlo concentration solvers of the mixing study and the mixing measures:
// conservation, boundedness, the random walk's variance 2 D t, reflecting walls, the measures
// of known profiles and the noise floor of binned samples.
#include <gtest/gtest.h>

#include <cmath>

#include "hybrid/fvm_concentration.hpp"
#include "hybrid/mixing.hpp"
#include "hybrid/random_walk.hpp"
#include "pamg/error.hpp"

namespace h = pamg::mps::hybrid;

namespace {
const h::FlowField& serpentine_flow() {
  static const h::ChannelGrid grid(h::ChannelParams{}, 6);
  static const h::FlowField flow = h::solve_flow(grid, h::FlowParams{});
  return flow;
}
}  // namespace

TEST(HybridMixing, MeasuresOfKnownProfiles) {
  h::OutletProfile p;
  for (int k = 0; k < 10; ++k) {
    p.y.push_back(k + 0.5);
    p.weight.push_back(1.0 + k % 3);
    p.c.push_back(k < 5 ? 0.0 : 1.0);  // unmixed
    p.c_error.push_back(0.0);
  }
  auto m = h::measure_profile(p);
  EXPECT_NEAR(m.segregation, 1.0, 1e-14);
  EXPECT_NEAR(m.mixing_index, 0.0, 1e-7);
  for (auto& c : p.c) c = 0.3;  // fully mixed
  m = h::measure_profile(p);
  EXPECT_NEAR(m.mixing_index, 1.0, 1e-12);
  EXPECT_NEAR(m.mean, 0.3, 1e-14);
}

TEST(HybridMixing, NoiseFloorOfBinnedSamplesIsSubtracted) {
  // Walkers of a fully mixed stream (c = 0 or 1 with probability 1/2 everywhere): the raw
  // binned variance is pure noise; subtracting the floor brings I near 0.
  h::OutletSamples s;
  h::WalkerRng rng(7, 0);
  for (int k = 0; k < 200000; ++k) s.add(rng.uniform(), rng.uniform() < 0.5 ? 1.0 : 0.0, k % 10);
  const auto m = h::measure_samples(s, 0.0, 1.0, 50, 10);
  EXPECT_GT(m.noise_floor, 0.5 * std::sqrt(0.25 * 50 / 200000.0));
  EXPECT_LT(m.segregation, 0.003);
  EXPECT_GT(m.mixing_index, 0.9);
  EXPECT_GT(m.mixing_index_error, 0.0);
}

TEST(HybridMixing, VelocityWeightedSlabSamplesRecoverAKnownProfile) {
  // Particles of a steady profile c(y) in a slab before the outlet, sampled every step: 16
  // rows (one particle per row and step, weight u(y)), plus a few strays near the walls where
  // the shifting moved a particle off its row (c = 0 or 1 there), each in a bin of its own.
  // Weighted by their velocity, the samples give the flux-weighted M of the rows; the grid's
  // outflow per bin gives each stray bin the weight of a full row and biases M low.
  auto u = [](double y) { return 6.0 * y * (1.0 - y); };
  auto c = [](double y) { return 0.5 * (1.0 + std::erf((y - 0.5) / 0.1)); };
  h::OutletSamples s;
  double wsum = 0, cw = 0;
  for (int m = 0; m < 16; ++m) {
    const double y = (m + 0.5) / 16;
    wsum += u(y);
    cw += u(y) * c(y);
  }
  const double mean = cw / wsum;
  double var = 0;
  for (int m = 0; m < 16; ++m) {
    const double y = (m + 0.5) / 16;
    var += u(y) * (c(y) - mean) * (c(y) - mean) / wsum;
  }
  const double exact = 1.0 - std::sqrt(var / (mean * (1.0 - mean)));
  for (int step = 0; step < 200; ++step) {
    for (int m = 0; m < 16; ++m) {
      const double y = (m + 0.5) / 16;
      s.add(y, c(y), step % 10, u(y));
    }
    if (step % 20 == 0)
      for (double y : {0.045, 0.075, 0.105, 0.895, 0.925, 0.955}) s.add(y, c(y), step % 10, u(y));
  }
  const auto m = h::measure_samples(s, 0.0, 1.0, 100, 10);
  EXPECT_NEAR(m.mixing_index, exact, 0.01 * exact);
  std::vector<double> bin_flux(100);
  for (int k = 0; k < 100; ++k) bin_flux[k] = u((k + 0.5) / 100) / 100;
  const auto biased = h::measure_samples(s, 0.0, 1.0, 100, 10, &bin_flux);
  EXPECT_LT(biased.mixing_index, 0.95 * exact);
}

TEST(HybridMixing, PointSamplesRecoverAThinLayerThatBinsBlur) {
  // A thin erf layer (delta = 0.003, the outlet's at Pe 1e6) off a bin edge, sampled at random
  // heights (one per row of 1/400000) with weight u(y): the unbinned measure recovers the continuous flow-weighted M
  // (quadrature on 200 000 points); 100 bins blur the layer and read M too high; the binned M
  // approaches the continuous one as the bins shrink below the layer.
  auto u = [](double y) { return 6.0 * y * (1.0 - y); };
  auto c = [](double y) { return 0.5 * (1.0 + std::erf((y - 0.5037) / 0.003)); };
  double wsum = 0, cw = 0, cw2 = 0;
  const int nq = 200000;
  for (int q = 0; q < nq; ++q) {
    const double y = (q + 0.5) / nq;
    wsum += u(y);
    cw += u(y) * c(y);
    cw2 += u(y) * c(y) * c(y);
  }
  const double mean = cw / wsum, var = cw2 / wsum - mean * mean;
  const double exact = 1.0 - std::sqrt(var / (mean * (1.0 - mean)));
  h::OutletSamples s;
  h::WalkerRng rng(3, 0);
  for (int k = 0; k < 400000; ++k) {  // jittered rows, as particles lie
    const double y = (k + rng.uniform()) / 400000;
    s.add(y, c(y), k % 10, u(y));
  }
  const auto m = h::measure_points(s, 10);
  EXPECT_NEAR(m.mixing_index, exact, 0.01 * exact);
  EXPECT_NEAR(m.mean, mean, 1e-3);
  EXPECT_GT(m.mixing_index_error, 0.0);
  EXPECT_LT(m.mixing_index_error, 0.01 * exact);
  const auto sweep = h::bin_sweep(s, 0.0, 1.0, {100, 400, 3200}, 10);
  ASSERT_EQ(sweep.size(), 3u);
  EXPECT_EQ(sweep[0].bins, 100);
  EXPECT_GT(sweep[0].measures.mixing_index, 1.2 * exact);  // the partition's blur
  EXPECT_NEAR(sweep[2].measures.mixing_index, exact, 0.03 * exact);
  EXPECT_LT(std::abs(sweep[2].measures.mixing_index - exact),
            std::abs(sweep[1].measures.mixing_index - exact));
}

TEST(HybridMixing, LimitersAreTvdAndSecondOrder) {
  for (auto l : {h::Limiter::minmod, h::Limiter::van_leer, h::Limiter::superbee}) {
    EXPECT_DOUBLE_EQ(h::limit(l, 1.0), 1.0) << h::to_string(l);
    EXPECT_EQ(h::limit(l, -0.5), 0.0);
    for (double r = 0.0; r < 10.0; r += 0.1) {
      EXPECT_LE(h::limit(l, r), std::min(2.0 * r, 2.0) + 1e-14);
      EXPECT_GE(h::limit(l, r), 0.0);
    }
  }
  EXPECT_EQ(h::parse_limiter("van_leer", "x"), h::Limiter::van_leer);
  EXPECT_THROW(h::parse_limiter("vanleer", "concentration.limiter"), pamg::Error);
}

TEST(HybridMixing, FvmConservesAndIsBounded) {
  const auto& f = serpentine_flow();
  for (auto lim : {h::Limiter::none, h::Limiter::van_leer}) {
    h::FvmParams p;
    p.peclet = 1e4;
    p.limiter = lim;
    const auto r = h::solve_fvm_concentration(f, p);
    ASSERT_TRUE(r.converged);
    EXPECT_GT(r.solves.iterations, 0);
    // What enters leaves: the flux-weighted outlet mean equals the inlet's (1/2 by symmetry
    // of the parabolic profile).
    const auto m = h::measure_profile(r.outlet);
    EXPECT_NEAR(m.mean, 0.5, 1e-6) << h::to_string(lim);
    for (double c : r.c) {
      EXPECT_GE(c, -1e-9);
      EXPECT_LE(c, 1.0 + 1e-9);
    }
  }
}

TEST(HybridMixing, UpwindMixesMoreThanTvdAtHighPeclet) {
  const auto& f = serpentine_flow();
  h::FvmParams p;
  p.peclet = 1e5;
  const double upwind = h::measure_profile(h::solve_fvm_concentration(f, p).outlet).mixing_index;
  p.limiter = h::Limiter::van_leer;
  const double tvd = h::measure_profile(h::solve_fvm_concentration(f, p).outlet).mixing_index;
  EXPECT_GT(upwind, tvd + 0.1);
}

TEST(HybridMixing, RandomWalkVarianceIsTwoDt) {
  // Walkers far from the walls of a wide straight channel at rest: the spread of each
  // coordinate after time t has variance 2 D t.
  h::ChannelParams c;
  c.periods = 0;
  c.width = 1.0;
  c.inlet_length = 1.0;
  c.outlet_length = 1.0;
  const h::ChannelGrid g(c, 64);
  const double D = 1e-4, dt = 0.01, t = 1.0, sd = std::sqrt(2 * D * dt);
  const int n = 20000, steps = static_cast<int>(t / dt);
  double sx = 0, sxx = 0, syy = 0;
  for (int k = 0; k < n; ++k) {
    h::WalkerRng rng(3, k);
    double x = 1.0, y = 0.5;
    for (int s = 0; s < steps; ++s) h::reflect_move(g, x, y, sd * rng.normal(), sd * rng.normal());
    sx += x - 1.0;
    sxx += (x - 1.0) * (x - 1.0);
    syy += (y - 0.5) * (y - 0.5);
  }
  const double var = 2 * D * t, se = var * std::sqrt(2.0 / n);  // standard error of a variance
  EXPECT_NEAR(sxx / n, var, 4 * se);
  EXPECT_NEAR(syy / n, var, 4 * se);
  EXPECT_NEAR(sx / n, 0.0, 4 * std::sqrt(var / n));
}

TEST(HybridMixing, ReflectingWallsKeepWalkersInTheFluid) {
  const auto& f = serpentine_flow();
  const auto& g = *f.grid;
  h::WalkerRng rng(5, 1);
  double x = 2.5, y = 0.5;  // in the first riser
  const double sd = 0.15 * g.h();  // steps shorter than a cell
  for (int s = 0; s < 200000; ++s) {
    h::reflect_move(g, x, y, sd * rng.normal(), sd * rng.normal());
    if (x >= g.length()) x = 2.5;  // only the walls are under test
    ASSERT_TRUE(g.fluid_at(x, y)) << "step " << s << " at (" << x << ", " << y << ")";
  }
}

TEST(HybridMixing, MonteCarloConservesTheStreams) {
  const auto& f = serpentine_flow();
  h::RandomWalkParams p;
  p.peclet = 1e3;
  p.walkers = 4000;
  const auto r = h::run_random_walk(f, p);
  EXPECT_EQ(r.lost, 0);
  EXPECT_EQ(static_cast<long long>(r.samples.y.size()), p.walkers);
  // Half the walkers carry c = 1; the measured mean is 1/2 within its sampling error.
  EXPECT_NEAR(r.measures.mean, 0.5, 4 * std::sqrt(0.25 / p.walkers));
  EXPECT_GT(r.measures.mixing_index, 0.0);
  EXPECT_LT(r.measures.mixing_index, 1.0);
  EXPECT_GT(r.measures.mixing_index_error, 0.0);
}
