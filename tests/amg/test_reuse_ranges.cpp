// The remap's values pass (galerkin_values.cpp) writes the first forward sweep's row ranges
// (first_sweep_ranges) of each level beside its restricted upper part (KCycleParts), so that the
// K-cycle built after a remap does not read the levels again for them. They must be the ranges
// first_sweep_ranges() finds on the remapped level and the kept colouring, at 1 and 2 threads,
// and the cycle built on them must be the fresh cycle bitwise.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "pamg/cycle_kernels.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/kcycle.hpp"

namespace {

using pamg::index_t;
using pamg::offset_t;

// a with row i coupled to row i + nx - 1 (-0.25 both ways, diagonals raised to match) for every
// 53rd row: entries that were not in the pattern, some across the smoother's blocks.
pamg::CsrMatrix with_diagonal_couplings(const pamg::CsrMatrix& a, index_t nx) {
  std::vector<std::vector<std::pair<index_t, double>>> rows(a.rows);
  for (index_t i = 0; i < a.rows; ++i)
    for (offset_t q = a.row_ptr[i]; q < a.row_ptr[i + 1]; ++q)
      rows[i].emplace_back(a.col[q], a.val[q]);
  auto add = [&](index_t i, index_t j, double v) {
    for (auto& [c, x] : rows[i])
      if (c == j) return void(x += v);
    rows[i].emplace_back(j, v);
  };
  for (index_t i = 0; i + nx - 1 < a.rows; i += 53) {
    const index_t j = i + nx - 1;
    add(i, j, -0.25), add(j, i, -0.25), add(i, i, 0.25), add(j, j, 0.25);
  }
  pamg::CsrMatrix m;
  m.rows = m.cols = a.rows;
  m.row_ptr.assign(1, 0);
  for (auto& r : rows) {
    std::sort(r.begin(), r.end());
    for (auto [j, v] : r) m.col.push_back(j), m.val.push_back(v);
    m.row_ptr.push_back(static_cast<offset_t>(m.col.size()));
  }
  return m;
}

std::vector<index_t> identity(index_t n) {
  std::vector<index_t> map(n);
  std::iota(map.begin(), map.end(), 0);
  return map;
}

// Every level whose restricted upper part the pass built has the ranges first_sweep_ranges()
// gives on its (kept) blocks; `checked` counts the levels compared.
void expect_ranges_of_the_pass(const pamg::Hierarchy& h, const pamg::KCycleParts& parts, int t,
                               int& checked) {
  checked = 0;
  for (int k = 0; k + 1 < h.num_levels(); ++k) {
    if (k >= static_cast<int>(parts.upper_built.size()) || !parts.upper_built[k]) continue;
    ++checked;
    const pamg::CsrView a = h.level(k).a.view();
    const auto fresh = pamg::first_sweep_ranges(a, parts.blocks[k]);
    ASSERT_GT(parts.first_ranges.size(), static_cast<std::size_t>(k));
    const auto& fused = parts.first_ranges[k];
    ASSERT_EQ(fused.size(), fresh.size()) << "level " << k << ", " << t << " threads";
    for (std::size_t q = 0; q < fresh.size(); ++q)
      ASSERT_EQ(fused[q], fresh[q]) << "level " << k << ", row " << q / 2 << ", " << t
                                    << " threads";
  }
}

}  // namespace

// New values on the old pattern, then new couplings: at 1 and 2 threads (the level-0 and level-1
// passes are parallel above 50 000 aggregates) the pass's ranges are first_sweep_ranges().
TEST(ReuseRanges, ValuesPassWritesTheFirstSweepRanges) {
  const index_t nx = 480;
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(nx, nx, 0.3, 11);
  pamg::CsrMatrix scaled = a;
  for (std::size_t q = 0; q < scaled.val.size(); ++q) scaled.val[q] *= 1.0 + 1e-3 * (q % 7);
  const pamg::CsrMatrix coupled = with_diagonal_couplings(a, nx);
  ASSERT_NE(coupled.col, a.col);
  const int saved = omp_get_max_threads();
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    pamg::Hierarchy h(a.view(), pamg::HierarchyParams{});
    ASSERT_GE(h.num_levels(), 3);
    ASSERT_GT(h.level(1).a.rows, 50000);
    pamg::KCycle cycle(h, {});
    pamg::KCycleParts parts = cycle.release_parts();
    ASSERT_TRUE(h.remap(scaled.view(), identity(a.rows), false, &parts));
    int checked = 0;
    expect_ranges_of_the_pass(h, parts, t, checked);
    EXPECT_GE(checked, 2);
    ASSERT_TRUE(parts.upper_built[0]);
    pamg::KCycle again(h, {}, std::move(parts));
    pamg::KCycleParts next = again.release_parts();
    ASSERT_TRUE(h.remap(coupled.view(), identity(a.rows), false, &next));
    // The fine level's pattern changed; the kept colouring still separates its blocks here.
    ASSERT_TRUE(next.upper_built[0]) << t << " threads";
    expect_ranges_of_the_pass(h, next, t, checked);
    EXPECT_GE(checked, 2);
  }
  omp_set_num_threads(saved);
}

// The cycle built on the remap's parts (its ranges not recomputed) applies as the fresh cycle
// on the remapped hierarchy, bitwise, and holds as much memory for its ranges.
TEST(ReuseRanges, CycleOnThePassRangesIsTheFreshCycle) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(200, 200, 0.3, 5);
  pamg::CsrMatrix scaled = a;
  for (std::size_t q = 0; q < scaled.val.size(); ++q) scaled.val[q] *= 1.0 + 2e-3 * (q % 5);
  pamg::HierarchyParams hp;
  hp.coarse_size = 200;  // several levels
  pamg::Hierarchy h(a.view(), hp);
  ASSERT_GE(h.num_levels(), 3);
  pamg::KCycleParts parts;
  {
    pamg::KCycle first(h, {});
    parts = first.release_parts();
  }
  ASSERT_TRUE(h.remap(scaled.view(), identity(a.rows), false, &parts));
  ASSERT_TRUE(parts.upper_built[0]);
  pamg::KCycle from_parts(h, {}, std::move(parts));
  pamg::KCycle fresh(h, {});
  for (int k = 0; k < h.num_levels(); ++k) {
    // The remap writes the upper parts with full columns, the fresh cycle with compact ones
    // where they fit (restricted_upper, 2 bytes an entry less): the same ranges' memory, the
    // parts' no smaller.
    EXPECT_EQ(from_parts.memory_bytes(k) - from_parts.restricted_bytes(k),
              fresh.memory_bytes(k) - fresh.restricted_bytes(k)) << "level " << k;
    EXPECT_GE(from_parts.restricted_bytes(k), fresh.restricted_bytes(k)) << "level " << k;
  }
  // The fresh cycle's level 0 has compact columns (a grid's columns lie near their rows).
  EXPECT_GT(from_parts.restricted_bytes(0), fresh.restricted_bytes(0));
  std::vector<double> r(a.rows), z1(a.rows), z2(a.rows);
  for (index_t i = 0; i < a.rows; ++i) r[i] = 1.0 + 0.01 * (i % 13);
  from_parts.apply(r, z1);
  fresh.apply(r, z2);
  EXPECT_EQ(z1, z2);
}
