// The line smoother's decision across a remap (KCycleParts::lines_absent): a level on which the
// last cycle had no lines is not searched again (the dam break's MPS rows never have lines, and
// the search was 92 % of the cycle's construction after a remap, docs/solver.md session 12);
// a level that had lines is searched again on the new values. Either way, on the values the
// decision was made for, the cycle built from the parts is the fresh cycle bitwise.
#include <gtest/gtest.h>

#include <numeric>
#include <utility>
#include <vector>

#include "pamg/cycle_kernels.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "problems.hpp"
#include "pamg/kcycle.hpp"

namespace {

using pamg::index_t;

using pamg::testing::identity_map;

pamg::CycleParams with_lines() {
  pamg::CycleParams c;
  c.line_smoother = true;
  return c;
}

// Scales every value by 1 + 2e-3 (q % 5): new values on the same pattern, the same kind.
pamg::CsrMatrix rescaled(pamg::CsrMatrix a) {
  for (std::size_t q = 0; q < a.val.size(); ++q) a.val[q] *= 1.0 + 2e-3 * static_cast<double>(q % 5);
  return a;
}

// The cycle from the remap's parts applied as a fresh cycle on the remapped hierarchy.
void expect_fresh_cycle(pamg::Hierarchy& h, pamg::KCycle& from_parts) {
  pamg::KCycle fresh(h, with_lines());
  const index_t n = h.level(0).a.rows;
  for (int k = 0; k < h.num_levels(); ++k) {
    // The remap writes the upper parts with full columns, the fresh cycle with compact ones
    // where they fit (restricted_upper, 2 bytes an entry less): the same ranges' memory, the
    // parts' no smaller.
    EXPECT_EQ(from_parts.memory_bytes(k) - from_parts.restricted_bytes(k),
              fresh.memory_bytes(k) - fresh.restricted_bytes(k)) << "level " << k;
    EXPECT_GE(from_parts.restricted_bytes(k), fresh.restricted_bytes(k)) << "level " << k;
  }
  std::vector<double> r(n), z1(n), z2(n);
  for (index_t i = 0; i < n; ++i) r[i] = 1.0 + 0.01 * static_cast<double>(i % 13);
  from_parts.apply(r, z1);
  fresh.apply(r, z2);
  EXPECT_EQ(z1, z2);
}

}  // namespace

// Isotropic rows: no lines anywhere; the parts say so, and the cycle built on them without a
// search is the fresh cycle (which searches and finds none).
TEST(ReuseLines, LevelsWithoutLinesAreNotSearchedAgainAndGiveTheFreshCycle) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(120, 120, 0.3, 5);
  pamg::HierarchyParams hp;
  hp.coarse_size = 200;  // several levels
  pamg::Hierarchy h(a.view(), hp);
  ASSERT_GE(h.num_levels(), 3);
  pamg::KCycleParts parts;
  {
    pamg::KCycle first(h, with_lines());
    parts = first.release_parts();
  }
  ASSERT_EQ(parts.lines_absent.size(), static_cast<std::size_t>(h.num_levels()));
  for (int k = 0; k < h.num_levels(); ++k) EXPECT_TRUE(parts.lines_absent[k]) << "level " << k;
  const pamg::CsrMatrix b = rescaled(a);
  ASSERT_TRUE(h.remap(b.view(), identity_map(a.rows), false, &parts));
  pamg::KCycle from_parts(h, with_lines(), std::move(parts));
  expect_fresh_cycle(h, from_parts);
  // The decision goes on to the next remap.
  pamg::KCycleParts next = from_parts.release_parts();
  for (int k = 0; k < h.num_levels(); ++k) EXPECT_TRUE(next.lines_absent[k]) << "level " << k;
}

// Anisotropic rows (eps = 1e-3: lines along x): the fine level had lines, so it is searched
// again after the remap and has them; the cycle is the fresh one.
TEST(ReuseLines, LevelsWithLinesAreSearchedAgain) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(64, 64, 1e-3);
  pamg::HierarchyParams hp;
  hp.coarse_size = 200;
  pamg::Hierarchy h(a.view(), hp);
  ASSERT_GE(h.num_levels(), 2);
  pamg::KCycleParts parts;
  {
    pamg::KCycle first(h, with_lines());
    parts = first.release_parts();
  }
  ASSERT_TRUE(parts.blocks[0].has_lines());
  EXPECT_FALSE(parts.lines_absent[0]);
  const pamg::CsrMatrix b = rescaled(a);
  ASSERT_TRUE(h.remap(b.view(), identity_map(a.rows), false, &parts));
  pamg::KCycle from_parts(h, with_lines(), std::move(parts));
  expect_fresh_cycle(h, from_parts);
  const pamg::KCycleParts next = from_parts.release_parts();
  EXPECT_TRUE(next.blocks[0].has_lines());
}

// The rule's limit, stated: the decision is the last full setup's, like the aggregates. Values
// that would now give lines (isotropic -> anisotropic on the same pattern) get none until the
// next full setup, which finds them.
TEST(ReuseLines, TheDecisionIsTheLastFullSetups) {
  const pamg::CsrMatrix iso = pamg::gallery::poisson2d(64, 64, 1.0);
  const pamg::CsrMatrix aniso = pamg::gallery::poisson2d(64, 64, 1e-3);
  ASSERT_EQ(iso.col, aniso.col);
  pamg::HierarchyParams hp;
  hp.coarse_size = 200;
  pamg::Hierarchy h(iso.view(), hp);
  pamg::KCycleParts parts;
  {
    pamg::KCycle first(h, with_lines());
    parts = first.release_parts();
  }
  ASSERT_TRUE(parts.lines_absent[0]);
  ASSERT_TRUE(h.remap(aniso.view(), identity_map(iso.rows), false, &parts));
  pamg::KCycle kept(h, with_lines(), std::move(parts));
  EXPECT_FALSE(kept.release_parts().blocks[0].has_lines());
  pamg::KCycle fresh(h, with_lines());
  EXPECT_TRUE(fresh.release_parts().blocks[0].has_lines());
}
