// The tank's memory estimate against a measured run (issue 10, run control): a small
// `pamg-mps tank --quasi-static` run as a child process (its own resident set, not the test
// program's) writes the estimate it printed and its peak resident set into summary.json; the
// estimate must be above the peak and at most 2 times it. A two-step run peaks lower than a
// whole one (the model's allocator retention, 1.4, is for whole runs; 3000 particles: 73 MB
// measured, 128 MB estimated), hence the wider bound than the 1.6 that test_flow_memory.cpp holds
// the model to against whole runs at 8.6x10^3 to 2x10^5 particles.
#include <gtest/gtest.h>

#include <fstream>

#include "resume_helpers.hpp"

namespace fs = std::filesystem;
using namespace resume_test;

// AddressSanitizer's shadow memory and redzones add to every resident set (the sanitizer stage of
// CI measured 408 MB against the 73 MB of the optimised build), so the bound, which is about the
// optimised build's allocations, is not checked there.
#if defined(__SANITIZE_ADDRESS__)
#define PAMG_TEST_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PAMG_TEST_ADDRESS_SANITIZER 1
#endif
#endif

TEST(TankMemory, EstimateBoundsTheMeasuredPeakOfASmallRun) {
#if defined(PAMG_TEST_ADDRESS_SANITIZER)
  GTEST_SKIP() << "resident sets under AddressSanitizer are not the optimised build's";
#endif
  const fs::path out = scratch("tank_memory");
  fs::create_directories(out);
  const fs::path scene = out / "scene.toml";
  std::ofstream(scene) << "[quasi_static]\nangles = 1\nmin_steps = 2\nmax_steps = 2\npressure_keep = 0.9\n";
  ASSERT_EQ(run_to_end({"tank", "--scene", scene.string(), "--quasi-static", "--particles", "3000", "--threads", "1",
                        "--quiet", "--no-plot", "--out", out.string()},
                       out.string() + ".err"),
            0)
      << slurp(out.string() + ".err");
  const auto js = summary(out);
  const double estimate = js["memory_estimate_bytes"].get<double>();
  const double peak = js["peak_rss_bytes"].get<double>();
  ASSERT_GT(peak, 0.0);
  EXPECT_GE(estimate / peak, 1.0) << "estimate " << estimate / 1e6 << " MB, peak " << peak / 1e6 << " MB";
  EXPECT_LE(estimate / peak, 2.0) << "estimate " << estimate / 1e6 << " MB, peak " << peak / 1e6 << " MB";
  // The stages are monotone and the first step (both systems and their hierarchies) is most of it.
  const auto& st = js["peak_rss_stages"];
  EXPECT_LE(st["after_fill"].get<double>(), st["after_solver"].get<double>());
  EXPECT_LE(st["after_solver"].get<double>(), st["after_first_step"].get<double>());
  EXPECT_LE(st["after_first_step"].get<double>(), peak);
  EXPECT_GT(st["after_first_step"].get<double>() - st["after_solver"].get<double>(), 0.5 * (peak - st["after_fill"].get<double>()));
}
