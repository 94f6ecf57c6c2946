// The numbering of the coarse levels (pamg/coarse_numbering.hpp): the permutation and its
// application are exact, RCM narrows a shuffled matrix, and a hierarchy built with it is the
// first-row hierarchy's first coarse level permuted, solves to the same tolerance, does not
// depend on the thread count, and refreshes to itself.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "pamg/coarse_numbering.hpp"
#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/krylov.hpp"
#include "problems.hpp"

namespace {

using pamg::CoarseNumbering;
using pamg::CsrMatrix;
using pamg::index_t;
using pamg::offset_t;

double entry(const CsrMatrix& a, index_t i, index_t j) {
  for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
    if (a.col[k] == j) return a.val[k];
  return 0.0;
}

index_t bandwidth(const CsrMatrix& a) {
  index_t b = 0;
  for (index_t i = 0; i < a.rows; ++i)
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      b = std::max(b, std::abs(a.col[k] - i));
  return b;
}

bool is_permutation_of(const std::vector<index_t>& order, index_t n) {
  std::vector<index_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<index_t> iota(static_cast<std::size_t>(n));
  std::iota(iota.begin(), iota.end(), 0);
  return sorted == iota;
}

std::vector<index_t> shuffled(index_t n, unsigned seed) {
  std::vector<index_t> p(static_cast<std::size_t>(n));
  std::iota(p.begin(), p.end(), 0);
  std::shuffle(p.begin(), p.end(), std::mt19937(seed));
  return p;
}

TEST(CoarseNumbering, PermuteSymmetricIsPAPt) {
  const CsrMatrix a = pamg::gallery::perturbed_poisson2d(7, 6, 0.3, 3);
  const std::vector<index_t> order = shuffled(a.rows, 5);
  const CsrMatrix p = pamg::permute_symmetric(a.view(), order);
  pamg::validate(p.view());  // sorted, unique columns
  ASSERT_EQ(p.nnz(), a.nnz());
  for (index_t r = 0; r < a.rows; ++r)
    for (index_t c = 0; c < a.rows; ++c) EXPECT_EQ(entry(p, r, c), entry(a, order[r], order[c]));
}

TEST(CoarseNumbering, PermuteRejectsWhatIsNotAPermutation) {
  const CsrMatrix a = pamg::gallery::poisson2d(3, 3);
  std::vector<index_t> twice = shuffled(a.rows, 1);
  twice[4] = twice[2];
  EXPECT_THROW(pamg::permute_symmetric(a.view(), twice), pamg::Error);
  std::vector<index_t> out_of_range = shuffled(a.rows, 1);
  out_of_range[0] = a.rows;
  EXPECT_THROW(pamg::permute_symmetric(a.view(), out_of_range), pamg::Error);
  EXPECT_THROW(pamg::permute_symmetric(a.view(), std::vector<index_t>(3, 0)), pamg::Error);
  EXPECT_THROW(pamg::parse_coarse_numbering("random"), pamg::Error);
  EXPECT_EQ(pamg::parse_coarse_numbering(pamg::to_string(CoarseNumbering::rcm)),
            CoarseNumbering::rcm);
}

TEST(CoarseNumbering, RcmIsAPermutationThatNarrowsAShuffledMatrix) {
  // A 40 x 40 grid shuffled has a bandwidth near n; RCM brings it back to about the grid's side.
  const CsrMatrix grid = pamg::gallery::poisson2d(40, 40);
  const CsrMatrix a = pamg::permute_symmetric(grid.view(), shuffled(grid.rows, 9));
  const std::vector<index_t> order = pamg::coarse_order(a.view(), CoarseNumbering::rcm);
  ASSERT_TRUE(is_permutation_of(order, a.rows));
  const CsrMatrix r = pamg::permute_symmetric(a.view(), order);
  EXPECT_GT(bandwidth(a), 1000);
  EXPECT_LE(bandwidth(r), 2 * 40);
  // Two components and a non-symmetric pattern: still a permutation.
  CsrMatrix two = pamg::gallery::poisson2d(5, 1);
  two.val[1] = 0.0;  // the values do not matter, the pattern does
  const std::vector<index_t> o2 = pamg::coarse_order(two.view(), CoarseNumbering::rcm);
  EXPECT_TRUE(is_permutation_of(o2, two.rows));
  const std::vector<index_t> row_order = pamg::coarse_order(a.view(), CoarseNumbering::first_row);
  ASSERT_TRUE(is_permutation_of(row_order, a.rows));
  EXPECT_TRUE(std::is_sorted(row_order.begin(), row_order.end()));
}

pamg::HierarchyParams numbered(CoarseNumbering k) {
  pamg::HierarchyParams p;
  p.coarse_numbering = k;
  p.coarse_size = 200;
  return p;
}

TEST(CoarseNumbering, HierarchyLevelOneIsTheFirstRowLevelPermuted) {
  const CsrMatrix a = pamg::gallery::perturbed_poisson2d(60, 60, 0.3, 11);
  pamg::Hierarchy first(a.view(), numbered(CoarseNumbering::first_row));
  pamg::Hierarchy rcm(a.view(), numbered(CoarseNumbering::rcm));
  ASSERT_GE(first.num_levels(), 3);
  ASSERT_GE(rcm.num_levels(), 3);
  const CsrMatrix& l1 = first.level(1).a;
  const std::vector<index_t> order = pamg::coarse_order(l1.view(), CoarseNumbering::rcm);
  const CsrMatrix expected = pamg::permute_symmetric(l1.view(), order);
  EXPECT_EQ(rcm.level(1).a.row_ptr, expected.row_ptr);
  EXPECT_EQ(rcm.level(1).a.col, expected.col);
  EXPECT_EQ(rcm.level(1).a.val, expected.val);
  // The aggregates of level 0 are the same sets, numbered by the order.
  for (index_t i = 0; i < a.rows; ++i) {
    const index_t c = first.level(0).to_coarse.aggregate[i];
    const index_t d = rcm.level(0).to_coarse.aggregate[i];
    ASSERT_EQ(c < 0, d < 0);
    if (c >= 0) {
      ASSERT_EQ(order[d], c) << "row " << i;
    }
  }
  // Every level's aggregates cover the next level's rows exactly (a permutation, no gaps).
  for (int k = 0; k + 1 < rcm.num_levels(); ++k) {
    std::vector<int> hit(static_cast<std::size_t>(rcm.level(k + 1).a.rows), 0);
    for (index_t c : rcm.level(k).to_coarse.aggregate)
      if (c >= 0) hit[c] = 1;
    EXPECT_EQ(std::count(hit.begin(), hit.end(), 1), rcm.level(k + 1).a.rows) << "level " << k;
  }
}

int solve_iterations(pamg::Hierarchy& h, const CsrMatrix& a, double& residual) {
  pamg::KCycle kc(h, pamg::CycleParams{});
  std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);
  pamg::SolveReport rep;
  pamg::krylov_solve(a.view(), kc, b, x, pamg::KrylovParams{}, rep);
  residual = pamg::testing::true_relative_residual(a, b, x);
  EXPECT_TRUE(rep.converged);
  return rep.iterations;
}

TEST(CoarseNumbering, RenumberedHierarchySolvesToTheSameTolerance) {
  const CsrMatrix a = pamg::gallery::perturbed_poisson2d(120, 120, 0.3, 4);
  pamg::Hierarchy first(a.view(), numbered(CoarseNumbering::first_row));
  pamg::Hierarchy rcm(a.view(), numbered(CoarseNumbering::rcm));
  double r_first = 0, r_rcm = 0;
  const int it_first = solve_iterations(first, a, r_first);
  const int it_rcm = solve_iterations(rcm, a, r_rcm);
  EXPECT_LE(r_first, 1e-8);
  EXPECT_LE(r_rcm, 1e-8);
  // The smoother's order changes with the numbering; the iterations may move by a few.
  EXPECT_LE(it_rcm, it_first + 2);
}

TEST(CoarseNumbering, SameHierarchyAtOneAndTwoThreads) {
  // 90 000 rows: above the parallel thresholds of the pairing and of the permutation.
  const CsrMatrix a = pamg::gallery::perturbed_poisson2d(300, 300, 0.4, 7);
  pamg::HierarchyParams p = numbered(CoarseNumbering::rcm);
  p.aggregation.block_rows = 20000;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  pamg::Hierarchy one(a.view(), p);
  omp_set_num_threads(2);
  pamg::Hierarchy two(a.view(), p);
  omp_set_num_threads(saved);
  ASSERT_EQ(one.num_levels(), two.num_levels());
  for (int k = 0; k < one.num_levels(); ++k) {
    EXPECT_EQ(one.level(k).to_coarse.aggregate, two.level(k).to_coarse.aggregate) << k;
    EXPECT_EQ(one.level(k).a.col, two.level(k).a.col) << k;
    EXPECT_EQ(one.level(k).a.val, two.level(k).a.val) << k;
  }
}

TEST(CoarseNumbering, RefreshOnTheSameMatrixKeepsTheNumberedLevels) {
  const CsrMatrix a = pamg::gallery::perturbed_poisson2d(60, 60, 0.3, 2);
  pamg::Hierarchy h(a.view(), numbered(CoarseNumbering::rcm));
  std::vector<CsrMatrix> before;
  for (int k = 0; k < h.num_levels(); ++k) before.push_back(h.level(k).a);
  h.refresh(a.view());
  for (int k = 0; k < h.num_levels(); ++k) {
    EXPECT_EQ(h.level(k).a.col, before[k].col) << k;
    EXPECT_EQ(h.level(k).a.val, before[k].val) << k;
  }
}

}  // namespace

namespace {

TEST(CoarseNumbering, IdentityRemapOfARenumberedHierarchyIsItsFreshSetup) {
  // The reuse path (hierarchy_remap.cpp) recomputes the levels from the passes, whose numbers
  // carry the order: a remap onto a scaled copy is the fresh renumbered setup of that copy.
  const CsrMatrix a = pamg::gallery::perturbed_poisson2d(70, 70, 0.3, 8);
  pamg::Hierarchy h(a.view(), numbered(CoarseNumbering::rcm));
  ASSERT_GE(h.num_levels(), 3);
  std::vector<index_t> identity(static_cast<std::size_t>(a.rows));
  std::iota(identity.begin(), identity.end(), 0);
  CsrMatrix scaled = a;
  for (double& v : scaled.val) v *= 1.7;
  ASSERT_TRUE(h.remap(scaled.view(), identity));
  pamg::Hierarchy fresh(scaled.view(), numbered(CoarseNumbering::rcm));
  ASSERT_EQ(h.num_levels(), fresh.num_levels());
  for (int k = 0; k < h.num_levels(); ++k) {
    EXPECT_EQ(h.level(k).a.row_ptr, fresh.level(k).a.row_ptr) << k;
    EXPECT_EQ(h.level(k).a.col, fresh.level(k).a.col) << k;
    ASSERT_EQ(h.level(k).a.val.size(), fresh.level(k).a.val.size());
    for (std::size_t q = 0; q < h.level(k).a.val.size(); ++q)
      ASSERT_NEAR(h.level(k).a.val[q], fresh.level(k).a.val[q],
                  1e-12 * std::abs(fresh.level(k).a.val[q]) + 1e-14)
          << k;
  }
}

}  // namespace
