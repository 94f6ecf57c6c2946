// The first forward sweep of a cycle, from x = 0, on its row ranges (first_sweep_ranges,
// smoother.cpp): bitwise the full sweep from zero, on any pattern and entry order.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <vector>

#include "pamg/cycle_kernels.hpp"
#include "pamg/error.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/gallery.hpp"
#include "pamg/kcycle.hpp"
#include "problems.hpp"

namespace {

using pamg::testing::inverse_diagonal;
using pamg::testing::random_vector;

// The entries of each row in a random order, and a few one-way couplings added far away (a
// pattern that is not symmetric, columns in every block).
pamg::CsrMatrix shuffled_with_far_entries(const pamg::CsrMatrix& a, unsigned seed) {
  std::mt19937 g(seed);
  pamg::CsrMatrix s;
  s.rows = s.cols = a.rows;
  s.row_ptr.assign(1, 0);
  for (pamg::index_t i = 0; i < a.rows; ++i) {
    std::vector<std::pair<pamg::index_t, double>> row;
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) row.emplace_back(a.col[k], a.val[k]);
    if (i % 7 == 0) {
      const auto j = static_cast<pamg::index_t>(g() % static_cast<unsigned>(a.rows));
      if (std::none_of(row.begin(), row.end(), [&](const auto& e) { return e.first == j; }))
        row.emplace_back(j, -0.01);
    }
    std::shuffle(row.begin(), row.end(), g);
    for (const auto& [j, v] : row) {
      s.col.push_back(j);
      s.val.push_back(v);
    }
    s.row_ptr.push_back(static_cast<pamg::offset_t>(s.col.size()));
  }
  return s;
}

void expect_bitwise_first_sweep(const pamg::CsrMatrix& a, int block_rows, const char* what) {
  const std::vector<double> inv = inverse_diagonal(a), b = random_vector(a.rows, 3);
  std::vector<float> val32(a.val.begin(), a.val.end());
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), block_rows);
  const auto ranges = pamg::first_sweep_ranges(a.view(), sb);
  ASSERT_EQ(ranges.size(), 2 * static_cast<std::size_t>(a.rows));
  for (const bool single : {false, true}) {
    const std::span<const float> v32 = single ? std::span<const float>(val32) : std::span<const float>();
    std::vector<double> ref(a.rows, 0.0), x(a.rows, 0.0);
    if (single)
      pamg::gauss_seidel_forward(a.view(), v32, inv, b, ref, sb);
    else
      pamg::gauss_seidel_forward(a.view(), inv, b, ref, sb);
    pamg::gauss_seidel_forward_from_zero(a.view(), v32, inv, b, x, sb, ranges);
    EXPECT_EQ(x, ref) << what << ", " << block_rows << "-row blocks, single " << single;
  }
}

}  // namespace

TEST(FirstSweep, IsBitwiseTheSweepFromZero) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(61, 53, 0.4, 5);  // 3233 rows
  for (int block_rows : {300, 450, 3233}) {  // 11 blocks (6 + 5), 8 blocks, one block
    expect_bitwise_first_sweep(a, block_rows, "perturbed Poisson");
    expect_bitwise_first_sweep(shuffled_with_far_entries(a, 7), block_rows, "shuffled, far entries");
  }
}

// With the columns in order a row's range stops at its diagonal (or, next to an earlier block,
// takes that block's entries): about half of the entries of a 5-point matrix.
TEST(FirstSweep, RangesHoldAboutHalfTheEntriesOfASortedMatrix) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(200, 200);
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 4096);
  const auto ranges = pamg::first_sweep_ranges(a.view(), sb);
  double entries = 0;
  for (std::size_t i = 0; i < ranges.size(); i += 2) entries += ranges[i + 1] - ranges[i];
  EXPECT_LT(entries, 0.5 * static_cast<double>(a.nnz()));
  EXPECT_GT(entries, 0.3 * static_cast<double>(a.nnz()));
}

TEST(FirstSweep, DoesNotDependOnThreads) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(300, 300);  // above the parallel bound
  const std::vector<double> inv(a.rows, 0.25), b = random_vector(a.rows, 4);
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 4096);
  const int saved = omp_get_max_threads();
  std::vector<std::vector<double>> results;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    const auto ranges = pamg::first_sweep_ranges(a.view(), sb);
    std::vector<double> x(a.rows, 0.0);
    pamg::gauss_seidel_forward_from_zero(a.view(), {}, inv, b, x, sb, ranges);
    results.push_back(x);
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(results[0], results[1]);
}

TEST(FirstSweep, RangesOfAnotherMatrixAreRefused) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(20, 20), c = pamg::gallery::poisson2d(20, 21);
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 64);
  const auto ranges = pamg::first_sweep_ranges(c.view(), pamg::color_blocks(c.view(), 64));
  std::vector<double> x(a.rows, 0.0), b(a.rows, 1.0), inv(a.rows, 0.25);
  EXPECT_THROW(pamg::gauss_seidel_forward_from_zero(a.view(), {}, inv, b, x, sb, ranges),
               pamg::Error);
}

// The cycle takes the ranges from restricted_upper's pass over the columns: the same ranges.
TEST(FirstSweep, RestrictedUpperWritesTheSameRanges) {
  const pamg::CsrMatrix base = pamg::gallery::perturbed_poisson2d(61, 53, 0.4, 5);
  pamg::HierarchyParams hp;
  hp.coarse_size = 100;
  const pamg::Hierarchy h(base.view(), hp);  // its aggregates, also for the shuffled rows
  const pamg::Level& l = h.level(0);
  for (const pamg::CsrMatrix& a : {base, shuffled_with_far_entries(base, 9)}) {
    const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 450);
    for (const bool single : {false, true}) {
      std::vector<float> val32;
      if (single) val32.assign(a.val.begin(), a.val.end());
      std::vector<std::uint32_t> ranges(2 * static_cast<std::size_t>(a.rows), 7);
      pamg::restricted_upper(a.view(), val32, sb, l.members_ptr, l.members, ranges);
      const auto expected = pamg::first_sweep_ranges(a.view(), sb);
      EXPECT_TRUE(std::equal(ranges.begin(), ranges.end(), expected.begin(), expected.end()))
          << "single " << single;
    }
  }
}
