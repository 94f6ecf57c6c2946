// Resource limits: a dam break that would need more memory than the machine has refuses to
// start, naming the estimate and what is available, before it writes or steps anything.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "temp_dir.hpp"
#include "common/resources.hpp"
#include "dam_break/memory.hpp"
#include "dam_break/run.hpp"
#include "pamg/error.hpp"
#include "memory_limit.hpp"

namespace db = pamg::mps::dam_break;

TEST(Resources, RequireMemoryNamesTheEstimateAndTheLimit) {
  EXPECT_NO_THROW(pamg::mps::require_memory(1e6, "small", 2'000'000));
  try {
    pamg::mps::require_memory(3e9, "the big run", 2'000'000'000);
    FAIL() << "no error";
  } catch (const pamg::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the big run needs an estimated 3.00 GB"), std::string::npos) << m;
    EXPECT_NE(m.find("2.00 GB available"), std::string::npos) << m;
  }
  EXPECT_GT(pamg::mps::available_memory_bytes(), 0u);  // this machine reports something
}

TEST(Resources, EstimateGrowsLinearlyWithTheParticles) {
  db::Scene s;
  s.fluid_particles = 5000;
  const db::MemoryEstimate small = db::estimate_memory(s);
  s.fluid_particles = 500'000;
  const db::MemoryEstimate big = db::estimate_memory(s);
  EXPECT_GT(small.bytes, 0.0);
  // Linear in the particles beyond the fixed part (the probe's bytes per row do not change).
  const double per_particle = (big.bytes - small.bytes) / double(big.particles - small.particles);
  EXPECT_GT(per_particle, 500.0);    // a particle and its PPE row cost more than 500 B ...
  EXPECT_LT(per_particle, 20000.0);  // ... and far less than 20 kB
}

TEST(Resources, DamBreakRefusesToStartBeyondTheMemoryLimit) {
  const auto out = test_temp_dir("pamg_memory_refusal");
  std::filesystem::remove_all(out);
  db::Scene s;
  s.fluid_particles = 200'000;
  // 50 MB: a 2e5-particle run needs more
  const auto refusal = pamg::testing::refusal_under_limit(
      "50000000", [&] { (void)db::run(s, {out.string(), false, false}); });
  if (!refusal) FAIL() << "no error";
  const std::string& m = *refusal;
  EXPECT_NE(m.find("needs an estimated"), std::string::npos) << m;
  EXPECT_NE(m.find("0.05 GB available"), std::string::npos) << m;
  EXPECT_NE(m.find("particles"), std::string::npos) << m;
  EXPECT_FALSE(std::filesystem::exists(out / "front.csv"));  // refused before anything ran
  std::filesystem::remove_all(out);
}
