// What the solver reports as its memory (HierarchyInfo::memory_bytes): the hierarchy and what
// the K-cycle builds on it, the restricted upper parts P^T U of the fused residual, which were
// left out before (72 MB of 313 MB on the seed's 10^6 matrix).
#include <gtest/gtest.h>

#include <cstddef>

#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/solver.hpp"

namespace {

// Bytes of the restricted upper parts and the first-sweep ranges of a cycle built the way the
// solver builds its own.
std::size_t restricted_bytes(const pamg::KCycle& cycle, int levels) {
  std::size_t bytes = 0;
  for (int k = 0; k + 1 < levels; ++k) bytes += static_cast<std::size_t>(cycle.memory_bytes(k));
  return bytes;
}

TEST(SetupMemory, SolverCountsTheCyclesRestrictedParts) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(300, 300);
  pamg::Params p;
  // BiCGSTAB: the Solver's hierarchy and cycle are then the ones built here (under `auto`
  // they would take quality pairing and the line smoother).
  p.krylov.method = pamg::KrylovMethod::bicgstab;
  pamg::Hierarchy h(a.view(), p.hierarchy);
  pamg::KCycle cycle(h, p.cycle);
  ASSERT_GT(h.num_levels(), 2);
  const std::size_t upper = restricted_bytes(cycle, h.num_levels());
  // The finest level's P^T U alone holds about 40 % of A's entries (4-byte columns and float
  // values) and a row pointer per aggregate.
  EXPECT_GT(static_cast<double>(upper), 0.3 * static_cast<double>(a.nnz()) * 8.0);

  pamg::Solver s(a.view(), p);
  const pamg::HierarchyInfo& info = s.hierarchy_info();
  EXPECT_EQ(info.memory_bytes, h.info().memory_bytes + upper);
  ASSERT_EQ(info.levels.size(), h.info().levels.size());
  EXPECT_EQ(info.levels[0].memory_bytes,
            h.info().levels[0].memory_bytes + static_cast<std::size_t>(cycle.memory_bytes(0)));
  // The coarsest level has no restricted part: its count is the hierarchy's.
  EXPECT_EQ(info.levels.back().memory_bytes, h.info().levels.back().memory_bytes);

  // refresh() builds a new cycle: the same count.
  s.refresh(a.view());
  EXPECT_EQ(s.hierarchy_info().memory_bytes, h.info().memory_bytes + upper);
}

TEST(SetupMemory, TwoPreSweepsBuildNoRestrictedParts) {
  // The fused residual needs one pre-smoothing sweep; with two, the cycle builds no P^T U and
  // the solver's count is the hierarchy's and the first sweep's ranges (8 bytes a row).
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(200, 200);
  pamg::Params p;
  p.krylov.method = pamg::KrylovMethod::bicgstab;  // as above
  p.cycle.pre_smooth = 2;
  pamg::Hierarchy h(a.view(), p.hierarchy);
  pamg::KCycle cycle(h, p.cycle);
  std::size_t ranges = 0;
  for (int k = 0; k + 1 < h.num_levels(); ++k) {
    EXPECT_EQ(cycle.restricted_bytes(k), 0.0);
    EXPECT_EQ(cycle.memory_bytes(k), 8.0 * h.level(k).a.rows);
    ranges += 8 * static_cast<std::size_t>(h.level(k).a.rows);
  }
  pamg::Solver s(a.view(), p);
  EXPECT_EQ(s.hierarchy_info().memory_bytes, h.info().memory_bytes + ranges);
}

}  // namespace
