// The sweeps' columns as 16-bit offsets from their rows (row_offsets16, smoother.cpp): bitwise
// the sweeps that read a.col, and none where one offset does not fit.
#include <gtest/gtest.h>

#include <vector>

#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/kcycle.hpp"
#include "problems.hpp"

namespace {

using pamg::testing::random_vector;

std::vector<double> inverse_diagonal(const pamg::CsrMatrix& a) {
  std::vector<double> inv(a.rows);
  for (pamg::index_t i = 0; i < a.rows; ++i)
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] == i) inv[i] = 1 / a.val[k];
  return inv;
}

// A diagonal matrix of n rows with one coupling from row `from` to row `to` (and back).
pamg::CsrMatrix diagonal_with_coupling(pamg::index_t n, pamg::index_t from, pamg::index_t to) {
  pamg::CsrMatrix a;
  a.rows = a.cols = n;
  a.row_ptr.assign(1, 0);
  for (pamg::index_t i = 0; i < n; ++i) {
    const pamg::index_t other = i == from ? to : i == to ? from : -1;
    if (other >= 0 && other < i) a.col.push_back(other), a.val.push_back(-0.5);
    a.col.push_back(i), a.val.push_back(2.0);
    if (other > i) a.col.push_back(other), a.val.push_back(-0.5);
    a.row_ptr.push_back(static_cast<pamg::offset_t>(a.col.size()));
  }
  return a;
}

}  // namespace

TEST(RowOffsets16, AreTheColumnsLessTheRow) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(61, 53, 0.4, 5);
  const auto off = pamg::row_offsets16(a.view());
  ASSERT_EQ(off.size(), static_cast<std::size_t>(a.nnz()));
  for (pamg::index_t i = 0; i < a.rows; ++i)
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      ASSERT_EQ(off[k], a.col[k] - i) << "row " << i << ", entry " << k;
}

TEST(RowOffsets16, NoneWhereOneOffsetDoesNotFit) {
  // The coupling runs both ways: rows 0 and 32 767 give +32 767 and -32 767, which fit; rows
  // 0 and 32 768 give +32 768, which does not.
  EXPECT_EQ(pamg::row_offsets16(diagonal_with_coupling(40000, 0, 32767).view()).size(),
            40000u + 2);
  EXPECT_EQ(pamg::row_offsets16(diagonal_with_coupling(40000, 0, 32768).view()).size(), 0u)
      << "row 0 to row 32 768 is +32 768";
  EXPECT_EQ(pamg::row_offsets16(diagonal_with_coupling(40000, 39999, 1000).view()).size(), 0u);
}

TEST(RowOffsets16, SweepsOnThemAreBitwiseTheSweepsOnTheColumns) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(61, 53, 0.4, 5);  // 3233 rows
  const std::vector<double> inv = inverse_diagonal(a), b = random_vector(a.rows, 3);
  const std::vector<float> val32(a.val.begin(), a.val.end());
  const auto off = pamg::row_offsets16(a.view());
  ASSERT_FALSE(off.size() == 0);
  for (int block_rows : {300, 3233}) {
    const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), block_rows);
    const auto ranges = pamg::first_sweep_ranges(a.view(), sb);
    for (const bool single : {false, true}) {
      const std::span<const float> v32 =
          single ? std::span<const float>(val32) : std::span<const float>();
      std::vector<double> ref(a.rows, 0.0), x(a.rows, 0.0);
      pamg::gauss_seidel_forward_from_zero(a.view(), v32, inv, b, ref, sb, ranges);
      pamg::gauss_seidel_forward_from_zero(a.view(), v32, inv, b, x, sb, ranges, off);
      EXPECT_EQ(x, ref) << "first sweep, " << block_rows << "-row blocks, single " << single;
      pamg::gauss_seidel_backward(a.view(), v32, inv, b, ref, sb);
      pamg::gauss_seidel_backward(a.view(), v32, inv, b, x, sb, off);
      EXPECT_EQ(x, ref) << "backward, " << block_rows << "-row blocks, single " << single;
      pamg::gauss_seidel_forward(a.view(), v32, inv, b, ref, sb);
      pamg::gauss_seidel_forward(a.view(), v32, inv, b, x, sb, off);
      EXPECT_EQ(x, ref) << "forward, " << block_rows << "-row blocks, single " << single;
    }
  }
}

TEST(RowOffsets16, SweepRefusesOffsetsOfAnotherMatrix) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(20, 20), c = pamg::gallery::poisson2d(20, 21);
  const auto off = pamg::row_offsets16(c.view());
  const std::vector<double> inv = inverse_diagonal(a), b(a.rows, 1.0);
  std::vector<double> x(a.rows, 0.0);
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 100);
  EXPECT_THROW(pamg::gauss_seidel_backward(a.view(), {}, inv, b, x, sb, off), pamg::Error);
}

TEST(RowOffsets16, TheCycleSweepsOnThemWhereTheyFit) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(64, 64);
  pamg::Hierarchy h(a.view(), pamg::HierarchyParams{});
  pamg::KCycle kc(h, pamg::CycleParams{});
  EXPECT_EQ(kc.sweep_column_bytes(0), 2.0);
}
