// The line smoother (amg/src/line_smoother.cpp; docs/solver.md, "The line smoother").
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/solver.hpp"
#include "pamg/vector_ops.hpp"
#include "problems.hpp"

namespace {

std::vector<double> inverse_diagonal(const pamg::CsrMatrix& a) {
  std::vector<double> inv(a.rows, 0.0);
  for (pamg::index_t i = 0; i < a.rows; ++i)
    for (auto k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] == i) inv[i] = 1.0 / a.val[k];
  return inv;
}

double residual_norm(const pamg::CsrMatrix& a, const std::vector<double>& b,
                     const std::vector<double>& x) {
  std::vector<double> r(a.rows);
  pamg::residual(a.view(), b, x, r);
  return std::sqrt(pamg::dot(r, r));
}

// A 1D Laplacian is one line: one forward sweep from zero is the exact solve.
TEST(LineSmoother, OneLineIsSolvedExactly) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(200, 1, 1e-3);
  pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 16384);
  ASSERT_TRUE(pamg::find_lines(a.view(), sb));
  ASSERT_EQ(sb.lines.unit_ptr.size(), 2u);
  const std::vector<double> inv = inverse_diagonal(a), b(a.rows, 1.0);
  std::vector<double> x(a.rows, 0.0);
  pamg::gauss_seidel_forward(a.view(), inv, b, x, sb);
  EXPECT_LT(residual_norm(a, b, x), 1e-10 * std::sqrt(static_cast<double>(a.rows)));
}

// Lines are found along the strong direction only, never on isotropic or MPS-like stencils.
TEST(LineSmoother, FoundOnAnisotropyOnly) {
  const pamg::CsrMatrix aniso = pamg::gallery::poisson2d(40, 30, 1e-2);
  pamg::SmootherBlocks sb = pamg::color_blocks(aniso.view(), 16384);
  ASSERT_TRUE(pamg::find_lines(aniso.view(), sb));
  EXPECT_EQ(sb.lines.unit_ptr.size(), 31u);  // 30 lines of 40 rows along x
  for (const pamg::CsrMatrix& a :
       {pamg::gallery::poisson2d(40, 30, 1.0), pamg::gallery::poisson3d(12, 12, 12),
        pamg::gallery::perturbed_poisson2d(40, 40, 0.3, 7)}) {
    pamg::SmootherBlocks s = pamg::color_blocks(a.view(), 16384);
    EXPECT_FALSE(pamg::find_lines(a.view(), s));
    EXPECT_FALSE(s.has_lines());
  }
}

// Forward then backward is a symmetric operator (FCG and CG need it): <S u, v> = <u, S v>,
// also with lines cut by the blocks.
TEST(LineSmoother, ForwardThenBackwardIsSymmetric) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(37, 23, 1e-3);
  for (int block_rows : {16384, 100}) {
    pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), block_rows);
    ASSERT_TRUE(pamg::find_lines(a.view(), sb));
    const std::vector<double> inv = inverse_diagonal(a);
    auto apply = [&](const std::vector<double>& r) {
      std::vector<double> x(a.rows, 0.0);
      pamg::gauss_seidel_forward(a.view(), inv, r, x, sb);
      pamg::gauss_seidel_backward(a.view(), inv, r, x, sb);
      return x;
    };
    const std::vector<double> u = pamg::testing::random_vector(a.rows, 1);
    const std::vector<double> v = pamg::testing::random_vector(a.rows, 2);
    const double uv = pamg::dot(apply(u), v), vu = pamg::dot(u, apply(v));
    EXPECT_NEAR(uv, vu, 1e-12 * std::abs(uv)) << "block_rows " << block_rows;
  }
}

// The sweep gives bitwise the same x at 1 and 2 threads (the blocks, not the threads, set it).
TEST(LineSmoother, SameResultAtOneAndTwoThreads) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(300, 200, 1e-3);
  pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 4096);
  ASSERT_TRUE(pamg::find_lines(a.view(), sb));
  const std::vector<double> inv = inverse_diagonal(a), b(a.rows, 1.0);
  std::vector<std::vector<double>> x(2, std::vector<double>(a.rows, 0.0));
  const int saved = omp_get_max_threads();
  for (int t = 0; t < 2; ++t) {
    omp_set_num_threads(t + 1);
    pamg::gauss_seidel_forward(a.view(), inv, b, x[t], sb);
    pamg::gauss_seidel_backward(a.view(), inv, b, x[t], sb);
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(x[0], x[1]);
}

// The point of it: on eps = 1e-3 the K-cycle with lines takes far fewer iterations (measured
// at 200 x 200: FCG 28 -> 12, BiCGSTAB 21 -> 8).
TEST(LineSmoother, CutsAnisotropicIterations) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(200, 200, 1e-3);
  const std::vector<double> b(a.rows, 1.0);
  for (auto method : {pamg::KrylovMethod::fcg, pamg::KrylovMethod::bicgstab}) {
    int iterations[2] = {0, 0};
    for (int line = 0; line < 2; ++line) {
      pamg::Params p;
      p.krylov.method = method;
      p.cycle.line_smoother = line == 1;
      pamg::Solver s(a.view(), p);
      std::vector<double> x(a.rows, 0.0);
      const pamg::SolveReport r = s.solve(b, x);
      ASSERT_TRUE(r.converged);
      iterations[line] = r.iterations;
    }
    EXPECT_LE(iterations[1], iterations[0] * 6 / 10)
        << "point " << iterations[0] << ", lines " << iterations[1];
  }
}

// A level swept by lines in the rows' order keeps the fused restricted residual (one matrix
// pass less per visit): the cycle must be the unfused one up to the order of the sums, in
// single and in double precision, and the fused part must be there (restricted_bytes).
TEST(LineSmoother, FusedResidualAfterALineSweepIsTheUnfusedOne) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(90, 90, 1e-3);
  std::vector<double> r(a.rows);
  for (pamg::index_t i = 0; i < a.rows; ++i) r[i] = std::sin(0.37 * i) + 0.1 * (i % 7);
  for (const bool single : {true, false}) {
    pamg::HierarchyParams hp;
    hp.coarse_size = 100;
    hp.single_precision_cycle = single;
    pamg::Hierarchy h(a.view(), hp);
    ASSERT_GT(h.num_levels(), 2);
    pamg::CycleParams cp;
    cp.line_smoother = true;
    std::vector<double> z[2];
    for (int unfused = 0; unfused < 2; ++unfused) {
      if (unfused == 1) setenv("PAMG_UNFUSED_CYCLE", "1", 1);
      pamg::KCycle cycle(h, cp);
      unsetenv("PAMG_UNFUSED_CYCLE");
      if (unfused == 0) {
        EXPECT_GT(cycle.restricted_bytes(0), 0.0) << "single " << single;
      }
      z[unfused].assign(a.rows, 0.0);
      cycle.apply(r, z[unfused]);
    }
    double diff = 0, norm = 0;
    for (pamg::index_t i = 0; i < a.rows; ++i) {
      diff = std::max(diff, std::abs(z[0][i] - z[1][i]));
      norm = std::max(norm, std::abs(z[1][i]));
    }
    EXPECT_LT(diff, 1e-9 * norm) << "single " << single;
  }
}

}  // namespace

namespace {

// A chain whose rows have two strong neighbours (-3, the rows next to them) and four weak ones
// (-weak, two and three rows away): 6 of an off-diagonal sum of 6 + 4 weak.
pamg::CsrMatrix dominance_chain(pamg::index_t n, double weak) {
  pamg::CsrMatrix a;
  a.rows = a.cols = n;  // row_ptr starts as {0}
  for (pamg::index_t i = 0; i < n; ++i) {
    for (pamg::index_t d = -3; d <= 3; ++d) {
      const pamg::index_t j = i + d;
      if (j < 0 || j >= n) continue;
      a.col.push_back(j);
      a.val.push_back(d == 0 ? 6.0 + 4.0 * weak + 1.0 : (d == 1 || d == -1) ? -3.0 : -weak);
    }
    a.row_ptr.push_back(static_cast<pamg::offset_t>(a.col.size()));
  }
  return a;
}

}  // namespace

// find_lines stops early where too few rows can have a strong pair (a necessary test without
// the ranking's branches, session 12). At weak = 0.5 the interior rows' strong pair carries
// exactly kDominant = 0.75 of their off-diagonal sum, which strong_pair accepts: the early test
// must let them through (its bound 2 m1 >= 0.75 total is met with equality). Slightly above it
// only two rows at each end (fewer weak couplings) keep a pair: 4 rows of 400 in lines.
TEST(LineSmoother, EarlyRefusalKeepsRowsAtTheDominanceBound) {
  const pamg::CsrMatrix at_bound = dominance_chain(400, 0.5);
  pamg::SmootherBlocks sb = pamg::color_blocks(at_bound.view(), 16384);
  ASSERT_TRUE(pamg::find_lines(at_bound.view(), sb, 0.9));
  // The interior rows form one line; the rows at the ends (three of each, fewer weak couplings)
  // are dominated more strongly and join it.
  EXPECT_EQ(sb.lines.unit_ptr.size(), 2u);
  const pamg::CsrMatrix above = dominance_chain(400, 0.5001);
  pamg::SmootherBlocks s = pamg::color_blocks(above.view(), 16384);
  EXPECT_FALSE(pamg::find_lines(above.view(), s, 0.05));
  EXPECT_FALSE(s.has_lines());
  ASSERT_TRUE(pamg::find_lines(above.view(), s, 0.005));  // the two lines of two rows
  EXPECT_EQ(s.lines.order.size(), 400u);
}

// find_lines counts the rows with a strong pair in pieces of 16384 rows and stops once the rows
// not yet looked at cannot bring the count to min_fraction (session 13). Here every row with a
// pair but four lies in the second half (an isotropic block, then an anisotropic one of as many
// rows, 80000 rows in all: several pieces, and two threads' shares): at min_fraction 0.5 the count
// reaches its bound only with the last pieces, and the lines must be found; above it, not.
TEST(LineSmoother, StrongRowsInTheLastPiecesStillCount) {
  const pamg::CsrMatrix iso = pamg::gallery::poisson2d(200, 200, 1.0);
  const pamg::CsrMatrix aniso = pamg::gallery::poisson2d(400, 100, 1e-2);
  pamg::CsrMatrix a;
  a.rows = a.cols = iso.rows + aniso.rows;
  for (const pamg::CsrMatrix* part : {&iso, &aniso}) {
    const pamg::index_t shift = part == &iso ? 0 : iso.rows;
    for (pamg::index_t i = 0; i < part->rows; ++i) {
      for (auto k = part->row_ptr[i]; k < part->row_ptr[i + 1]; ++k) {
        a.col.push_back(part->col[k] + shift);
        a.val.push_back(part->val[k]);
      }
      a.row_ptr.push_back(static_cast<pamg::offset_t>(a.col.size()));
    }
  }
  const int threads = omp_get_max_threads();
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 16384);
    ASSERT_TRUE(pamg::find_lines(a.view(), sb, 0.5)) << t << " threads";
    std::size_t in_lines = 0;
    for (std::size_t u = 0; u + 1 < sb.lines.unit_ptr.size(); ++u) {
      const auto size = sb.lines.unit_ptr[u + 1] - sb.lines.unit_ptr[u];
      in_lines += size >= 2 ? static_cast<std::size_t>(size) : 0;
    }
    EXPECT_EQ(in_lines, static_cast<std::size_t>(aniso.rows));
    pamg::SmootherBlocks s = pamg::color_blocks(a.view(), 16384);
    EXPECT_FALSE(pamg::find_lines(a.view(), s, 0.51)) << t << " threads";
    EXPECT_FALSE(s.has_lines());
  }
  omp_set_num_threads(threads);
}
