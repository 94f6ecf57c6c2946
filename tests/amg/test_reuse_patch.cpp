// Hierarchy::remap keeps the last coarse pattern where it holds and rebuilds only the coarse rows
// whose pattern changed (galerkin_patch.hpp), also when the coarse rows were renumbered (rows and
// aggregates appearing and disappearing at a free surface). Each coarse level must be exactly
// what galerkin() gives on the same aggregates: the same CSR, every value bit for bit.
#include <gtest/gtest.h>
#include <omp.h>

#include <map>
#include <set>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "problems.hpp"
#include "reuse_fixtures.hpp"

namespace {

using pamg::index_t;
using pamg::offset_t;
using namespace pamg::testing;

// a with rows i and j coupled (-0.5 both ways, the diagonals raised to match).
pamg::CsrMatrix with_link(const pamg::CsrMatrix& a, index_t i, index_t j) {
  std::vector<std::map<index_t, double>> rows(a.rows);
  for (index_t r = 0; r < a.rows; ++r)
    for (offset_t q = a.row_ptr[r]; q < a.row_ptr[r + 1]; ++q) rows[r][a.col[q]] = a.val[q];
  rows[i][j] += -0.5, rows[j][i] += -0.5, rows[i][i] += 0.5, rows[j][j] += 0.5;
  pamg::CsrMatrix m;
  m.rows = m.cols = a.rows;
  m.row_ptr.assign(1, 0);
  for (const auto& r : rows) {
    for (auto [c, v] : r) m.col.push_back(c), m.val.push_back(v);
    m.row_ptr.push_back(static_cast<offset_t>(m.col.size()));
  }
  return m;
}

// Rows of `after` that gained a column `before` lacked, and rows that lost one (same rows).
void count_changes(const pamg::CsrMatrix& before, const pamg::CsrMatrix& after, int& gained,
                   int& lost) {
  gained = lost = 0;
  ASSERT_EQ(before.rows, after.rows);
  for (index_t i = 0; i < after.rows; ++i) {
    const std::set<index_t> b(before.col.begin() + before.row_ptr[i],
                              before.col.begin() + before.row_ptr[i + 1]);
    const std::set<index_t> a(after.col.begin() + after.row_ptr[i],
                              after.col.begin() + after.row_ptr[i + 1]);
    bool g = false, l = false;
    for (index_t j : a) g |= !b.count(j);
    for (index_t j : b) l |= !a.count(j);
    gained += g, lost += l;
  }
}

}  // namespace

// One remap in which some coarse rows gain an entry (a new far coupling) and others lose one
// (the last step's far coupling gone): those rows rebuilt, no level built anew, every level
// galerkin()'s bitwise.
TEST(ReusePatch, RowsGainingAndLosingEntriesAreGalerkinsBitwise) {
  const Column c = column(70, 70, 0.0);
  const index_t n = c.a.rows;
  pamg::Hierarchy h(c.a.view(), small_coarse());
  ASSERT_GE(h.num_levels(), 3);
  const auto identity = identity_map(n);
  const pamg::CsrMatrix first = with_link(c.a, 0, n - 1);
  ASSERT_TRUE(h.remap(first.view(), identity));
  expect_one_pass_galerkin(h);
  EXPECT_GE(phases(h, "galerkin_patch"), 1);
  EXPECT_EQ(phases(h, "galerkin"), 0);
  const pamg::CsrMatrix level1 = h.level(1).a;
  const pamg::CsrMatrix second = with_link(c.a, n / 3, n - 1);
  ASSERT_TRUE(h.remap(second.view(), identity));
  expect_one_pass_galerkin(h);
  EXPECT_EQ(phases(h, "galerkin"), 0);
  int gained = 0, lost = 0;
  count_changes(level1, h.level(1).a, gained, lost);
  EXPECT_GE(gained, 1);
  EXPECT_GE(lost, 1);
  // And back: an unchanged pattern needs no row rebuilt after this one.
  ASSERT_TRUE(h.remap(second.view(), identity));
  expect_one_pass_galerkin(h);
  EXPECT_EQ(phases(h, "galerkin_patch"), 0);
  EXPECT_EQ(phases(h, "galerkin"), 0);
}

// The surface moving: rows appear and disappear, so aggregates do, and the coarse rows are
// renumbered; the last pattern, renumbered as they were, is kept where it holds, and every level
// is galerkin()'s bitwise, step after step.
TEST(ReusePatch, RenumberedCoarseRowsAreGalerkinsBitwise) {
  Column prev = column(70, 70, 0.0);
  pamg::Hierarchy h(prev.a.view(), small_coarse());
  ASSERT_GE(h.num_levels(), 3);
  int renumbered = 0;
  for (double phase : {0.3, 0.6, 0.9, 1.2}) {
    const Column next = column(70, 70, phase);
    const index_t coarse_before = h.level(1).a.rows;
    ASSERT_TRUE(h.remap(next.a.view(), row_map(prev, next))) << "phase " << phase;
    expect_one_pass_galerkin(h);
    EXPECT_EQ(phases(h, "galerkin"), 0) << "phase " << phase;
    renumbered += h.level(1).a.rows != coarse_before;
    prev = next;
  }
  EXPECT_GE(renumbered, 1) << "the steps did not change the coarse rows";
  (void)kcycle_iterations(h);  // and the K-cycle on it converges (kcycle_iterations checks)
}

// Above the parallel threshold (more than 50 000 aggregates) the values pass flags the changed
// rows from several threads: at 1 and 2 threads the levels are galerkin()'s bitwise.
TEST(ReusePatch, PatchedRowsAreTheSameAtOneAndTwoThreads) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(480, 480, 0.3, 11);
  const pamg::CsrMatrix m = changed_pattern(a);
  const auto identity = identity_map(a.rows);
  const int saved = omp_get_max_threads();
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    pamg::Hierarchy h(a.view(), pamg::HierarchyParams{});
    ASSERT_GT(h.level(1).a.rows, 50000);
    ASSERT_TRUE(h.remap(m.view(), identity));
    expect_one_pass_galerkin(h);
    EXPECT_GE(phases(h, "galerkin_patch"), 1) << t << " threads";
    EXPECT_EQ(phases(h, "galerkin"), 0) << t << " threads";
  }
  omp_set_num_threads(saved);
}
