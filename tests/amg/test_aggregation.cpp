#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"

namespace {

// Random sparse matrices with a positive diagonal and mostly negative off-diagonals: the
// property tests below run on many of them.
pamg::CsrMatrix random_matrix(pamg::index_t n, std::uint64_t seed, bool symmetric) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<pamg::index_t> pick(0, n - 1);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  std::vector<pamg::index_t> ri, ci;
  std::vector<double> v;
  std::vector<double> rowsum(n, 0.0);
  for (pamg::index_t i = 0; i < n; ++i)
    for (int e = 0; e < 4; ++e) {
      const pamg::index_t j = pick(rng);
      if (j == i) continue;
      const double w = -u(rng);
      ri.push_back(i), ci.push_back(j), v.push_back(w);
      rowsum[i] -= w;
      if (symmetric) ri.push_back(j), ci.push_back(i), v.push_back(w), rowsum[j] -= w;
    }
  for (pamg::index_t i = 0; i < n; ++i) ri.push_back(i), ci.push_back(i), v.push_back(rowsum[i] + 0.01);
  return pamg::from_triplets(n, n, ri, ci, v, pamg::Duplicates::sum);
}

void check_partition(const pamg::Aggregates& agg, std::size_t rows, int max_size) {
  ASSERT_EQ(agg.aggregate.size(), rows);
  std::vector<int> size(agg.count, 0);
  for (pamg::index_t c : agg.aggregate) {
    ASSERT_GE(c, -1);
    ASSERT_LT(c, agg.count);
    if (c >= 0) ++size[c];
  }
  for (int s : size) {
    EXPECT_GE(s, 1);  // every coarse index is used
    EXPECT_LE(s, max_size);
  }
}

}  // namespace

TEST(Aggregation, PairsCoverEveryRowOnceWithAtMostTwo) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const pamg::CsrMatrix a = random_matrix(300 + 17 * seed, seed, seed % 2 == 0);
    const pamg::Aggregates agg = pamg::pairwise_aggregation(a.view(), {}, true, pamg::is_symmetric(a.view()));
    check_partition(agg, a.rows, 2);
  }
}

TEST(Aggregation, DoublePairwiseAggregatesHoldAtMostFour) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const pamg::CsrMatrix a = random_matrix(500, seed, seed % 2 == 1);
    const pamg::Aggregates first = pamg::pairwise_aggregation(a.view(), {}, true, pamg::is_symmetric(a.view()));
    const pamg::CsrMatrix a1 = pamg::galerkin(a.view(), first);
    const pamg::Aggregates second = pamg::pairwise_aggregation(a1.view(), {}, false, pamg::is_symmetric(a1.view()));
    check_partition(pamg::compose(first, second), a.rows, 4);
  }
  // On the 5-point Laplacian the coarsening ratio of a double pass is about 4.
  const pamg::CsrMatrix p = pamg::gallery::poisson2d(64, 64);
  const pamg::Aggregates first = pamg::pairwise_aggregation(p.view(), {}, true, pamg::is_symmetric(p.view()));
  const pamg::CsrMatrix p1 = pamg::galerkin(p.view(), first);
  const pamg::Aggregates both = pamg::compose(first, pamg::pairwise_aggregation(p1.view(), {}, false, pamg::is_symmetric(p1.view())));
  EXPECT_NEAR(static_cast<double>(p.rows) / both.count, 4.0, 0.2);
}

TEST(Aggregation, DominantRowsAreLeftOut) {
  pamg::CsrMatrix a = pamg::gallery::poisson2d(10, 10);
  // Make row 37 strongly diagonally dominant: it must not be aggregated.
  for (pamg::offset_t k = a.row_ptr[37]; k < a.row_ptr[38]; ++k)
    if (a.col[k] == 37) a.val[k] = 100;
  const pamg::Aggregates agg = pamg::pairwise_aggregation(a.view(), {}, true, pamg::is_symmetric(a.view()));
  EXPECT_EQ(agg.aggregate[37], -1);
  int left_out = 0;
  for (pamg::index_t c : agg.aggregate) left_out += c < 0;
  EXPECT_EQ(left_out, 1);
}

TEST(Aggregation, PairsFollowStrongCouplingsOfAnisotropy) {
  // -u_xx - 0.01 u_yy: y-couplings are weak, so every pair lies along x.
  const pamg::index_t nx = 20;
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(nx, nx, 0.01);
  const pamg::Aggregates agg = pamg::pairwise_aggregation(a.view(), {}, true, pamg::is_symmetric(a.view()));
  for (pamg::index_t i = 0; i + nx < a.rows; ++i)
    EXPECT_NE(agg.aggregate[i], agg.aggregate[i + nx]) << "row " << i;
}

TEST(Aggregation, GalerkinPreservesRowSumsAndTotal) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const pamg::CsrMatrix a = random_matrix(400, 100 + seed, seed % 2 == 0);
    const pamg::Aggregates agg = pamg::pairwise_aggregation(a.view(), {}, false, pamg::is_symmetric(a.view()));
    const pamg::CsrMatrix c = pamg::galerkin(a.view(), agg);
    ASSERT_EQ(c.rows, agg.count);
    // Coarse row sum of I = sum of the fine row sums of the members of I.
    std::vector<double> fine(agg.count, 0.0), coarse(agg.count, 0.0);
    for (pamg::index_t i = 0; i < a.rows; ++i)
      for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) fine[agg.aggregate[i]] += a.val[k];
    for (pamg::index_t i = 0; i < c.rows; ++i)
      for (pamg::offset_t k = c.row_ptr[i]; k < c.row_ptr[i + 1]; ++k) coarse[i] += c.val[k];
    for (pamg::index_t i = 0; i < c.rows; ++i) EXPECT_NEAR(coarse[i], fine[i], 1e-12 * (1 + std::abs(fine[i])));
    EXPECT_NO_THROW(pamg::validate(c.view(), {.positive_diagonal = false}));
  }
}

TEST(Aggregation, GalerkinEqualsTripleProduct) {
  const pamg::CsrMatrix a = random_matrix(60, 5, false);
  const pamg::Aggregates agg = pamg::pairwise_aggregation(a.view(), {}, true, pamg::is_symmetric(a.view()));
  const pamg::CsrMatrix c = pamg::galerkin(a.view(), agg);
  // Dense P^T A P with P_ij = 1 when row i is in aggregate j.
  std::vector<double> dense(static_cast<std::size_t>(agg.count) * agg.count, 0.0);
  for (pamg::index_t i = 0; i < a.rows; ++i)
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const pamg::index_t I = agg.aggregate[i], J = agg.aggregate[a.col[k]];
      if (I >= 0 && J >= 0) dense[static_cast<std::size_t>(I) * agg.count + J] += a.val[k];
    }
  std::vector<double> from_csr(dense.size(), 0.0);
  for (pamg::index_t i = 0; i < c.rows; ++i)
    for (pamg::offset_t k = c.row_ptr[i]; k < c.row_ptr[i + 1]; ++k)
      from_csr[static_cast<std::size_t>(i) * agg.count + c.col[k]] = c.val[k];
  for (std::size_t k = 0; k < dense.size(); ++k) EXPECT_NEAR(from_csr[k], dense[k], 1e-13);
}

TEST(Aggregation, GalerkinRejectsWrongSize) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(4, 4);
  pamg::Aggregates agg;
  agg.aggregate.assign(3, 0);
  agg.count = 1;
  EXPECT_THROW(pamg::galerkin(a.view(), agg), pamg::Error);
}

TEST(Aggregation, BlockedPairingIsTheSameAtOneAndTwoThreads) {
  // 90 000 rows (above the parallel threshold) in blocks of 20 000: five blocks pair in
  // parallel; the aggregates must not depend on the thread count, and no pair crosses a block.
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(300, 300, 0.4, 7);
  pamg::AggregationParams p;
  p.block_rows = 20000;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const pamg::Aggregates one = pamg::pairwise_aggregation(a.view(), p, true, true);
  omp_set_num_threads(2);
  const pamg::Aggregates two = pamg::pairwise_aggregation(a.view(), p, true, true);
  omp_set_num_threads(saved);
  EXPECT_EQ(one.count, two.count);
  EXPECT_EQ(one.aggregate, two.aggregate);
  check_partition(one, a.rows, 2);
  const std::vector<pamg::index_t> starts = pamg::pairing_block_starts(a.view(), p.block_rows);
  ASSERT_GE(starts.size(), 5u);  // four or five blocks (a last sliver joins its neighbour)
  auto block = [&](pamg::index_t i) {
    return std::upper_bound(starts.begin(), starts.end(), i) - starts.begin() - 1;
  };
  std::vector<std::ptrdiff_t> block_of(one.count, -1);
  for (pamg::index_t i = 0; i < a.rows; ++i) {
    const pamg::index_t c = one.aggregate[i];
    if (c < 0) continue;
    if (block_of[c] < 0) block_of[c] = block(i);
    EXPECT_EQ(block_of[c], block(i)) << "aggregate " << c << " crosses a block edge";
  }
  // Aggregates are numbered in the order of their first row, as without blocks.
  pamg::index_t last = -1;
  for (pamg::index_t c : one.aggregate)
    if (c > last) {
      EXPECT_EQ(c, last + 1);
      last = c;
    }
}

TEST(Aggregation, OneBlockIsTheUnblockedPairing) {
  const pamg::CsrMatrix a = random_matrix(5000, 3, true);
  pamg::AggregationParams whole, one_block;
  whole.block_rows = 0;
  one_block.block_rows = a.rows;
  const auto x = pamg::pairwise_aggregation(a.view(), whole, true, true);
  const auto y = pamg::pairwise_aggregation(a.view(), one_block, true, true);
  EXPECT_EQ(x.aggregate, y.aggregate);
  one_block.block_rows = -1;
  EXPECT_THROW(pamg::pairwise_aggregation(a.view(), one_block, true, true), pamg::Error);
}

TEST(Aggregation, BlockCutsFallBetweenGridLines) {
  // A 5-point grid in natural order: the fewest couplings cross a cut at the start of a grid
  // line (nx of them, against nx + 1 inside a line), so every cut lands on a multiple of nx,
  // within a quarter block of its target; the blocks cover the rows in order.
  const pamg::index_t nx = 317;
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(nx, 300);
  const pamg::index_t block = 20000;
  const std::vector<pamg::index_t> starts = pamg::pairing_block_starts(a.view(), block);
  ASSERT_GE(starts.size(), 3u);
  EXPECT_EQ(starts.front(), 0);
  EXPECT_EQ(starts.back(), a.rows);
  for (std::size_t b = 1; b + 1 < starts.size(); ++b) {
    EXPECT_EQ(starts[b] % nx, 0) << "cut " << b << " at row " << starts[b];
    EXPECT_LE(std::abs(starts[b] - static_cast<pamg::index_t>(b) * block), block / 4);
    EXPECT_GT(starts[b], starts[b - 1]);
  }
  EXPECT_EQ(pamg::pairing_block_starts(a.view(), 0), (std::vector<pamg::index_t>{0, a.rows}));
  EXPECT_EQ(pamg::pairing_block_starts(a.view(), a.rows),
            (std::vector<pamg::index_t>{0, a.rows}));
}

// Builds the hierarchy of a at 1 and 2 threads and expects every level's aggregates and matrix
// bit for bit the same, with at least 3 levels; returns the 1-thread one.
pamg::Hierarchy expect_same_hierarchy_at_one_and_two_threads(const pamg::CsrMatrix& a,
                                                             const pamg::HierarchyParams& p) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  pamg::Hierarchy one(a.view(), p);
  omp_set_num_threads(2);
  const pamg::Hierarchy two(a.view(), p);
  omp_set_num_threads(saved);
  EXPECT_EQ(one.num_levels(), two.num_levels());
  EXPECT_GE(one.num_levels(), 3);
  for (int k = 0; k < std::min(one.num_levels(), two.num_levels()); ++k) {
    EXPECT_EQ(one.level(k).to_coarse.aggregate, two.level(k).to_coarse.aggregate) << "level " << k;
    EXPECT_EQ(one.level(k).a.col, two.level(k).a.col) << "level " << k;
    EXPECT_EQ(one.level(k).a.val, two.level(k).a.val) << "level " << k;
  }
  return one;
}

TEST(Aggregation, CoarseLevelsUnderThreeBlocksPairInFour) {
  // pairing_block_rows, the coarse levels' block size: a pass past the parallel threshold that
  // block_rows would cut into fewer than three blocks pairs in four (a quarter of the rows, at
  // least 16 384), so a coarse level does not pair on one thread; below the threshold, or in
  // three blocks or more, block_rows itself. It knows the rows and block_rows, not the threads.
  EXPECT_EQ(pamg::pairing_block_rows(63000, 65536), 16384);    // the seed's level 2
  EXPECT_EQ(pamg::pairing_block_rows(126000, 65536), 31500);   // its level 1, second pass
  EXPECT_EQ(pamg::pairing_block_rows(251000, 65536), 65536);   // four blocks already
  EXPECT_EQ(pamg::pairing_block_rows(1000000, 65536), 65536);
  EXPECT_EQ(pamg::pairing_block_rows(40000, 65536), 65536);    // serial below kParallelRows
  EXPECT_EQ(pamg::pairing_block_rows(100000, 0), 0);           // 0: the sequential pairing
  EXPECT_EQ(pamg::pairing_block_rows(100000, 8000), 8000);     // never larger than asked
  // A hierarchy whose level 1 (about 75 000 rows) falls under the rule: every level's
  // aggregates and matrices the same at 1 and 2 threads.
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(550, 550, 0.4, 5);
  const pamg::HierarchyParams p;
  const pamg::Hierarchy one = expect_same_hierarchy_at_one_and_two_threads(a, p);
  const pamg::index_t level1 = one.level(1).a.rows;
  ASSERT_GT(level1, 50000);
  ASSERT_LT(pamg::pairing_block_rows(level1, p.aggregation.block_rows), p.aggregation.block_rows);
}

TEST(Aggregation, BlocksPairAGridAsTheSequentialPairingDoes) {
  // Each block counts its couplings to later blocks, as the sequential pairing sees them when
  // it reaches the block; with the cuts between grid lines the first pass on a 5-point grid is
  // the sequential one, row for row (at 10^6 rows: 8 iterations with and without blocks, where
  // the earlier in-block counts gave 10-12).
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(400, 400);
  pamg::AggregationParams seq, blocked;
  seq.block_rows = 0;
  blocked.block_rows = 20000;
  const pamg::Aggregates x = pamg::pairwise_aggregation(a.view(), seq, true, true);
  const pamg::Aggregates y = pamg::pairwise_aggregation(a.view(), blocked, true, true);
  EXPECT_EQ(x.count, y.count);
  EXPECT_EQ(x.aggregate, y.aggregate);
}

TEST(Aggregation, DefaultHierarchyIsTheSameAtOneAndTwoThreads) {
  // The default blocks (AggregationParams::block_rows) on a matrix large enough for several of
  // them and for the parallel loops: every level's aggregates and matrices agree bit for bit.
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(420, 420, 0.4, 5);
  pamg::HierarchyParams p;
  ASSERT_GT(p.aggregation.block_rows, 0);
  ASSERT_GT(a.rows, 2 * p.aggregation.block_rows);
  expect_same_hierarchy_at_one_and_two_threads(a, p);
}
