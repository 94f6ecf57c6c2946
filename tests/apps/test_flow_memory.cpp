// The flow solver's memory estimate before a run, and the tank's refusal to start a run that
// the machine cannot hold (the model's fit to measured peaks is in docs/tank.md).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include "temp_dir.hpp"
#include "flow/memory.hpp"
#include "pamg/error.hpp"
#include "hybrid/particle_solver.hpp"
#include "tank/run.hpp"
#include "memory_limit.hpp"

namespace flow = pamg::mps::flow;

TEST(FlowMemory, GrowsWithParticlesAndNeighbours) {
  const auto a = flow::estimate_flow_memory(3, 100'000, 3.1, "pa-amg", 1);
  const auto b = flow::estimate_flow_memory(3, 200'000, 3.1, "pa-amg", 1);
  const auto c = flow::estimate_flow_memory(2, 200'000, 3.1, "pa-amg", 1);
  ASSERT_TRUE(a.known && b.known && c.known);
  // Above the 1.17 GB measured at 9.2x10^4 tank particles, and linear but for the process.
  EXPECT_GT(a.bytes, 1.17e9 * 100'000 / 92'488);
  EXPECT_NEAR(b.bytes - a.bytes, a.bytes - flow::estimate_flow_memory(3, 0, 3.1, "pa-amg", 1).bytes,
              1e-6 * a.bytes);
  EXPECT_LT(c.bytes, b.bytes);  // 31 neighbours in 2D against 126 in 3D
  EXPECT_NE(b.detail.find("126 neighbours"), std::string::npos) << b.detail;
  // Without implicit systems (an explicit diffusion) only the particles and the base remain.
  const auto explicit_only = flow::estimate_flow_memory(2, 200'000, 3.1, "pa-amg", 1, 0);
  const auto one_system = flow::estimate_flow_memory(2, 200'000, 3.1, "pa-amg", 1, 1);
  EXPECT_LT(explicit_only.bytes, one_system.bytes);
  EXPECT_LT(one_system.bytes, c.bytes);
  EXPECT_GT(explicit_only.bytes, explicit_only.base);
}

// The peaks of `pamg-mps tank --quasi-static` at theta = 0.9, 2 threads, whole runs (measured
// with /usr/bin/time: session 11 at 1.2x10^5 and 2x10^5, session 12 at 8.6x10^3 and 3.0x10^4;
// docs/history/tank-log.md, "Session 12: ... the memory estimate"): the estimate is above each
// and at most 60 % above (the model before session 12 was 35 % below at 3x10^4 and 25-30 % below
// the two largest).
TEST(FlowMemory, BoundsTheQuasiStaticTanksMeasuredPeaks) {
  const std::pair<long long, double> measured[] = {
      {8'608, 209e6}, {30'236, 816e6}, {119'510, 2.583e9}, {199'588, 4.590e9}};
  for (const auto& [particles, peak] : measured) {
    const auto e = flow::estimate_flow_memory(3, particles, 3.1, "pa-amg", 2);
    ASSERT_TRUE(e.known);
    EXPECT_GE(e.bytes / peak, 1.0) << particles << " particles: " << e.bytes / 1e9 << " GB";
    EXPECT_LE(e.bytes / peak, 1.6) << particles << " particles: " << e.bytes / 1e9 << " GB";
  }
}

// The conservative pressure weights (quasi_static.pressure_force = "conservative") are counted:
// the estimate grows by them and bounds the conservative frozen runs' measured peaks (session 16,
// 1 thread: cons16's 279 MB / 1.031 GB at 8.6x10^3 / 3.0x10^4 solved them twice, weights16's
// 238 MB at 8.6x10^3 once; docs/history/tank-log.md).
TEST(FlowMemory, CountsTheConservativePressureWeights) {
  const auto plain = flow::estimate_flow_memory(3, 30'236, 3.1, "pa-amg", 1);
  const auto conservative = flow::estimate_flow_memory(3, 30'236, 3.1, "pa-amg", 1, 2, true);
  ASSERT_TRUE(plain.known && conservative.known);
  EXPECT_GT(conservative.bytes, plain.bytes + 0.1e9);  // ~10 KB a particle at the least
  EXPECT_NE(conservative.detail.find("conservative pressure weights"), std::string::npos) << conservative.detail;
  EXPECT_EQ(plain.detail.find("conservative"), std::string::npos) << plain.detail;
  const std::pair<long long, double> measured[] = {{8'608, 279e6}, {30'236, 1.031e9}};
  for (const auto& [particles, peak] : measured)
    EXPECT_GE(flow::estimate_flow_memory(3, particles, 3.1, "pa-amg", 1, 2, true).bytes, peak) << particles;
}

TEST(FlowMemory, UnknownForADirectSolverAndRefusesBadArguments) {
  EXPECT_FALSE(flow::estimate_flow_memory(3, 1000, 3.1, "direct", 1).known);
  EXPECT_THROW(flow::estimate_flow_memory(4, 1000, 3.1, "pa-amg", 1), pamg::Error);
  EXPECT_THROW(flow::estimate_flow_memory(3, -1, 3.1, "pa-amg", 1), pamg::Error);
  EXPECT_THROW(flow::estimate_flow_memory(3, 1000, 0.0, "pa-amg", 1), pamg::Error);
  EXPECT_THROW(flow::estimate_flow_memory(3, 1000, 3.1, "pa-amg", 1, -1), pamg::Error);
}

TEST(FlowMemory, TankRefusesToStartBeyondTheMemoryLimit) {
  const auto out = test_temp_dir("pamg_tank_memory_refusal");
  std::filesystem::remove_all(out);
  pamg::mps::tank::Scene s;
  s.particles = 200'000;
  // 0.5 GB: 2x10^5 tank particles need ~6.5
  const auto refusal = pamg::testing::refusal_under_limit(
      "500000000", [&] { pamg::mps::tank::run(s, {out.string(), false, false}); });
  if (!refusal) FAIL() << "no error";
  const std::string& m = *refusal;
  EXPECT_NE(m.find("needs an estimated"), std::string::npos) << m;
  EXPECT_NE(m.find("the tank with"), std::string::npos) << m;
  EXPECT_FALSE(std::filesystem::exists(out / "torque.csv"));  // refused before a step
  std::filesystem::remove_all(out);
}

TEST(FlowMemory, HybridRefusesParticlesBeyondTheMemoryLimit) {
  namespace h = pamg::mps::hybrid;
  h::ChannelParams c;
  c.periods = 0;
  c.inlet_length = 2.0;
  c.outlet_length = 2.0;
  const h::ChannelGrid g(c, 8);
  const h::FlowField f = h::solve_flow(g, h::FlowParams{});
  h::HybridRunParams p;
  p.hybrid.particles_per_width = 2000;  // 1.6x10^7 particles: several GB
  const auto refusal = pamg::testing::refusal_under_limit("500000000", [&] { (void)h::run_hybrid(f, p); });
  if (!refusal) FAIL() << "no error";
  const std::string& m = *refusal;
  EXPECT_NE(m.find("needs an estimated"), std::string::npos) << m;
  EXPECT_NE(m.find("the hybrid with"), std::string::npos) << m;
}
