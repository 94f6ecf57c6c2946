// The row sums of the K-cycle's kernels (amg/src/row_dot.hpp: one running sum, two entries per
// trip of the loop) against the plain loop of one entry per trip, bitwise, on rows of every
// length from 0 to 40 (the tail of one entry, and rows shorter than a trip): the full
// Gauss-Seidel sweeps, the restricted residual and the product with inner products.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "pamg/cycle_kernels.hpp"
#include "pamg/gallery.hpp"
#include "pamg/kcycle.hpp"
#include "problems.hpp"

namespace {

using pamg::index_t;
using pamg::offset_t;
using pamg::testing::random_vector;

// Row i holds lengths[i % lengths.size()] entries (at least its diagonal, unless the length is
// 0), columns at random in order, a dominant diagonal.
pamg::CsrMatrix rows_of_lengths(index_t n, const std::vector<int>& lengths, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<index_t> column(0, n - 1);
  std::uniform_real_distribution<double> value(-1.0, 0.3);
  pamg::CsrMatrix a;
  a.rows = a.cols = n;
  for (index_t i = 0; i < n; ++i) {
    const int len = std::min<int>(lengths[i % lengths.size()], n);
    std::vector<index_t> cols;
    if (len > 0) cols.push_back(i);
    while (static_cast<int>(cols.size()) < len) {
      const index_t j = column(rng);
      if (std::find(cols.begin(), cols.end(), j) == cols.end()) cols.push_back(j);
    }
    std::sort(cols.begin(), cols.end());
    double off = 0;
    std::vector<double> vals;
    for (index_t j : cols) {
      vals.push_back(j == i ? 0.0 : value(rng));
      off += std::abs(vals.back());
    }
    for (std::size_t q = 0; q < cols.size(); ++q)
      if (cols[q] == i) vals[q] = off + 1.0;
    a.col.insert(a.col.end(), cols.begin(), cols.end());
    a.val.insert(a.val.end(), vals.begin(), vals.end());
    a.row_ptr.push_back(static_cast<offset_t>(a.col.size()));
  }
  return a;
}

const std::vector<int> kLengths = {0, 1, 2, 3, 4, 5, 7, 8, 9, 13, 16, 17, 31, 40};

template <class V>
double one_chain(const pamg::CsrMatrix& a, const V* val, const std::vector<double>& x, index_t i) {
  double s = 0;
  for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) s += static_cast<double>(val[k]) * x[a.col[k]];
  return s;
}

std::vector<double> inverse_diagonal(const pamg::CsrMatrix& a) {
  std::vector<double> inv(a.rows, 1.0);
  for (index_t i = 0; i < a.rows; ++i)
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] == i) inv[i] = 1 / a.val[k];
  return inv;
}

// The sweep of one entry per trip (main before session 13), in the blocks' order: the colours
// in turn, a colour's blocks in the order of sb.blocks, a block's rows up (forward) or down.
template <class V>
void one_chain_sweep(const pamg::CsrMatrix& a, const V* val, const std::vector<double>& inv,
                     const std::vector<double>& b, std::vector<double>& x,
                     const pamg::SmootherBlocks& sb, bool forward) {
  const index_t colors = static_cast<index_t>(sb.color_ptr.size()) - 1;
  for (index_t ci = 0; ci < colors; ++ci) {
    const index_t c = forward ? ci : colors - 1 - ci;
    for (index_t q = sb.color_ptr[c]; q < sb.color_ptr[c + 1]; ++q) {
      const index_t lo = sb.blocks[q] * sb.block_rows, hi = std::min(a.rows, lo + sb.block_rows);
      for (index_t t = 0; t < hi - lo; ++t) {
        const index_t i = forward ? lo + t : hi - 1 - t;
        double s = b[i];
        for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
          s -= static_cast<double>(val[k]) * x[a.col[k]];
        x[i] += s * inv[i];
      }
    }
  }
}

}  // namespace

// y = A x on rows of 0-40 entries, double and float values: the plain loop's sums, bitwise.
TEST(RowDot, ProductOfRowsOfEveryLengthIsThePlainLoop) {
  const pamg::CsrMatrix a = rows_of_lengths(3000, kLengths, 1);
  const std::vector<float> val32(a.val.begin(), a.val.end());
  const std::vector<double> x = random_vector(a.rows, 2);
  for (bool single : {false, true}) {
    std::vector<double> y(a.rows);
    pamg::spmv_dots(a.view(), single ? std::span<const float>(val32) : std::span<const float>(),
                    x, y, {}, nullptr);
    for (index_t i = 0; i < a.rows; ++i)
      ASSERT_EQ(y[i], single ? one_chain(a, val32.data(), x, i) : one_chain(a, a.val.data(), x, i))
          << "row " << i << " of " << a.row_ptr[i + 1] - a.row_ptr[i] << " entries, single " << single;
  }
}

// Forward and backward sweeps, double and float values, one block and blocks that cut
// couplings, on rows of every length, a 5-point matrix and rows of one to three entries:
// bitwise the sweep of one entry per trip.
TEST(RowDot, SweepsAreThePlainLoopsSweep) {
  const std::vector<pamg::CsrMatrix> cases = {rows_of_lengths(2000, kLengths, 3),
                                              pamg::gallery::poisson2d(40, 37),
                                              rows_of_lengths(1500, {1, 2, 3}, 4)};
  int checked = 0;
  for (const pamg::CsrMatrix& a : cases)
    for (int block_rows : {64, 1 << 20}) {
      const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), block_rows);
      const std::vector<double> inv = inverse_diagonal(a), b = random_vector(a.rows, 5);
      const std::vector<float> val32(a.val.begin(), a.val.end());
      for (bool single : {false, true}) {
        std::vector<double> x(a.rows, 0.0), ref(a.rows, 0.0);
        for (bool forward : {true, false}) {
          if (single) {
            one_chain_sweep(a, val32.data(), inv, b, ref, sb, forward);
            (forward ? pamg::gauss_seidel_forward(a.view(), val32, inv, b, x, sb)
                     : pamg::gauss_seidel_backward(a.view(), val32, inv, b, x, sb));
          } else {
            one_chain_sweep(a, a.val.data(), inv, b, ref, sb, forward);
            (forward ? pamg::gauss_seidel_forward(a.view(), inv, b, x, sb)
                     : pamg::gauss_seidel_backward(a.view(), inv, b, x, sb));
          }
          EXPECT_EQ(x, ref) << a.rows << " rows, blocks " << block_rows << " single " << single
                            << " forward " << forward;
          EXPECT_GT(*std::max_element(ref.begin(), ref.end()), 0.01);  // not a sweep of zeros
          ++checked;
        }
      }
    }
  EXPECT_EQ(checked, 3 * 2 * 2 * 2);
}

// rc = -(P^T U) x: each aggregate's row summed as the plain loop sums it, on aggregates of
// one to seven rows (restricted rows of 0 to about 140 entries).
TEST(RowDot, RestrictedResidualIsThePlainLoop) {
  const pamg::CsrMatrix a = rows_of_lengths(4000, kLengths, 6);
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 500);
  const std::vector<float> val32(a.val.begin(), a.val.end());
  std::vector<index_t> members_ptr = {0}, members;
  for (index_t i = 0; i < a.rows; ++i) {
    members.push_back(i);
    const index_t size = members.size() - members_ptr.back();
    if (size >= 1 + i % 7 || i + 1 == a.rows) members_ptr.push_back(static_cast<index_t>(members.size()));
  }
  const std::vector<double> x = random_vector(a.rows, 7);
  for (bool single : {false, true}) {
    const pamg::RestrictedUpper ru = pamg::restricted_upper(
        a.view(), single ? std::span<const float>(val32) : std::span<const float>(), sb,
        members_ptr, members);
    std::vector<double> rc(ru.rows);
    pamg::restrict_after_forward_sweep(ru, x, rc);
    for (index_t c = 0; c < ru.rows; ++c) {
      double s = 0;
      for (offset_t k = ru.row_ptr[c]; k < ru.row_ptr[c + 1]; ++k)
        s += (single ? static_cast<double>(ru.val32[k]) : ru.val[k]) * x[ru.col[k]];
      ASSERT_EQ(rc[c], s) << "aggregate " << c << " single " << single;
    }
  }
}

// The odd last entry is summed without a branch (row_dot.hpp): an even row reads its last
// entry again and adds a signed zero in its place. On x with an infinity and a NaN in it, every
// row is still the plain loop's sum, bit for bit: a row of even length that ends on the
// infinity is inf, not the NaN of a product masked by multiplying it with zero.
TEST(RowDot, ProductWithInfiniteAndNanEntriesIsThePlainLoop) {
  const pamg::CsrMatrix a = rows_of_lengths(3000, kLengths, 9);
  std::vector<double> x = random_vector(a.rows, 10);
  // The last column of the first row of 4 entries (even: its last entry is read again).
  index_t even = 0;
  while (a.row_ptr[even + 1] - a.row_ptr[even] != 4) ++even;
  const index_t inf_col = a.col[a.row_ptr[even + 1] - 1];
  x[inf_col] = std::numeric_limits<double>::infinity();
  x[(inf_col + 1234) % a.rows] = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> y(a.rows);
  pamg::spmv_dots(a.view(), {}, x, y, {}, nullptr);
  int finite_rows = 0;
  for (index_t i = 0; i < a.rows; ++i) {
    const double ref = one_chain(a, a.val.data(), x, i);
    ASSERT_EQ(std::memcmp(&y[i], &ref, sizeof ref) == 0 || (std::isnan(ref) && std::isnan(y[i])), true)
        << "row " << i << ": " << y[i] << " against " << ref;
    finite_rows += std::isfinite(y[i]);
  }
  EXPECT_TRUE(std::isinf(y[even])) << y[even];
  EXPECT_GT(finite_rows, a.rows / 2);
}

// The first sweep from zero on its ranges (lengths of both parities here, so the branch-free
// odd entry): bitwise the full sweep of one entry per trip from x = 0.
TEST(RowDot, FirstSweepOfRangesOfEveryLengthIsThePlainSweepFromZero) {
  const pamg::CsrMatrix a = rows_of_lengths(3000, kLengths, 11);
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 256);
  const auto ranges = pamg::first_sweep_ranges(a.view(), sb);
  const std::vector<double> inv = inverse_diagonal(a), b = random_vector(a.rows, 12);
  const std::vector<float> val32(a.val.begin(), a.val.end());
  int odd = 0;
  for (std::size_t i = 0; i < ranges.size(); i += 2) odd += (ranges[i + 1] - ranges[i]) % 2;
  EXPECT_GT(odd, a.rows / 8);
  EXPECT_LT(odd, 7 * a.rows / 8);
  for (bool single : {false, true}) {
    std::vector<double> x(a.rows, 0.0), ref(a.rows, 0.0);
    if (single)
      one_chain_sweep(a, val32.data(), inv, b, ref, sb, true);
    else
      one_chain_sweep(a, a.val.data(), inv, b, ref, sb, true);
    pamg::gauss_seidel_forward_from_zero(
        a.view(), single ? std::span<const float>(val32) : std::span<const float>(), inv, b, x,
        sb, ranges);
    EXPECT_EQ(x, ref) << "single " << single;
  }
}

// Rows of 11-15 entries in a seed-like mix (trips of the pairs' loop 5-7), so row_plan
// (row_dot.hpp) takes the fixed trip count of the window form; rows 50, 150, ... (1 %) hold
// 0, 1, 3 or 30 entries, outside any window.
std::vector<int> window_lengths(index_t n) {
  const std::vector<int> mix = {11, 12, 12, 12, 12, 13, 13, 13, 13, 13, 13, 14, 14, 14, 15, 15};
  const std::vector<int> outside = {0, 1, 3, 30};
  std::vector<int> len(n);
  for (index_t i = 0; i < n; ++i)
    len[i] = i % 100 == 50 ? outside[(i / 100) % outside.size()] : mix[i % mix.size()];
  return len;
}

// The window form of the products (double and float; an infinity at the last column of a row
// of 12 entries, so the slots past its end read it again and their sums are inf or NaN, none of
// them picked) is the plain loop's, bit for bit, the rows outside the window included; the
// sweeps on these rows (the odd entry masked) too.
TEST(RowDot, RowsOfAFixedTripCountAreThePlainLoop) {
  constexpr index_t n = 6400;  // at least row_plan's kWindowRows
  const pamg::CsrMatrix a = rows_of_lengths(n, window_lengths(n), 13);
  const std::vector<float> val32(a.val.begin(), a.val.end());
  std::vector<double> x = random_vector(a.rows, 14);
  index_t twelve = 0;
  while (a.row_ptr[twelve + 1] - a.row_ptr[twelve] != 12) ++twelve;
  x[a.col[a.row_ptr[twelve + 1] - 1]] = std::numeric_limits<double>::infinity();
  for (bool single : {false, true}) {
    std::vector<double> y(a.rows);
    pamg::spmv_dots(a.view(), single ? std::span<const float>(val32) : std::span<const float>(),
                    x, y, {}, nullptr);
    for (index_t i = 0; i < a.rows; ++i) {
      const double ref =
          single ? one_chain(a, val32.data(), x, i) : one_chain(a, a.val.data(), x, i);
      ASSERT_EQ(std::memcmp(&y[i], &ref, sizeof ref) == 0 || (std::isnan(ref) && std::isnan(y[i])),
                true)
          << "row " << i << " of " << a.row_ptr[i + 1] - a.row_ptr[i] << " entries: " << y[i]
          << " against " << ref << ", single " << single;
    }
    EXPECT_TRUE(std::isinf(y[twelve])) << y[twelve];
  }
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 128);
  const std::vector<double> inv = inverse_diagonal(a), b = random_vector(a.rows, 15);
  for (bool single : {false, true}) {
    std::vector<double> xs(a.rows, 0.0), ref(a.rows, 0.0);
    for (bool forward : {true, false}) {
      if (single) {
        one_chain_sweep(a, val32.data(), inv, b, ref, sb, forward);
        (forward ? pamg::gauss_seidel_forward(a.view(), val32, inv, b, xs, sb)
                 : pamg::gauss_seidel_backward(a.view(), val32, inv, b, xs, sb));
      } else {
        one_chain_sweep(a, a.val.data(), inv, b, ref, sb, forward);
        (forward ? pamg::gauss_seidel_forward(a.view(), inv, b, xs, sb)
                 : pamg::gauss_seidel_backward(a.view(), inv, b, xs, sb));
      }
      EXPECT_EQ(xs, ref) << "single " << single << " forward " << forward;
    }
  }
}
