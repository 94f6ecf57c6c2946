// The single-precision overloads of the Gauss-Seidel sweeps (smoother.cpp) with val32 empty
// sweep on a's double values (they read through a null pointer before session 14), and values
// of another size are refused with pamg::Error.
#include <gtest/gtest.h>

#include <vector>

#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/kcycle.hpp"
#include "problems.hpp"

using pamg::testing::inverse_diagonal;

TEST(SweepValues, EmptySinglePrecisionValuesSweepTheDoubleValues) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(41, 37, 0.4, 5);
  const std::vector<double> inv = inverse_diagonal(a), b = pamg::testing::random_vector(a.rows, 3);
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 300);
  std::vector<double> ref(a.rows, 0.0), x(a.rows, 0.0);
  pamg::gauss_seidel_forward(a.view(), inv, b, ref, sb);
  pamg::gauss_seidel_forward(a.view(), std::span<const float>(), inv, b, x, sb);
  EXPECT_EQ(x, ref) << "forward";
  pamg::gauss_seidel_backward(a.view(), inv, b, ref, sb);
  pamg::gauss_seidel_backward(a.view(), std::span<const float>(), inv, b, x, sb);
  EXPECT_EQ(x, ref) << "backward";
}

TEST(SweepValues, ValuesOfAnotherSizeAreRefused) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(20, 20);
  const std::vector<double> inv = inverse_diagonal(a), b(a.rows, 1.0);
  const std::vector<float> short_values(a.val.begin(), a.val.end() - 1);
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 100);
  const auto ranges = pamg::first_sweep_ranges(a.view(), sb);
  std::vector<double> x(a.rows, 0.0);
  EXPECT_THROW(pamg::gauss_seidel_forward(a.view(), short_values, inv, b, x, sb), pamg::Error);
  EXPECT_THROW(pamg::gauss_seidel_backward(a.view(), short_values, inv, b, x, sb), pamg::Error);
  EXPECT_THROW(
      pamg::gauss_seidel_forward_from_zero(a.view(), short_values, inv, b, x, sb, ranges),
      pamg::Error);
}
