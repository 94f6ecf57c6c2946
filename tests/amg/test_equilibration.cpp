// Diagonal equilibration by pamg::Solver (Params::equilibration): when it is chosen, and that a
// scaled solve converges on the caller's residual ||b - A x|| / ||b||, recomputed here from
// the returned x in long double. The rows-scaled case is in test_failure_modes.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/params.hpp"
#include "pamg/solver.hpp"
#include "problems.hpp"

namespace {

using pamg::CsrMatrix;
using pamg::Equilibration;

using pamg::testing::true_relative_residual;

std::vector<double> field(pamg::index_t n) {
  std::vector<double> x(n);
  for (pamg::index_t i = 0; i < n; ++i) x[i] = std::cos(0.07 * i) + 0.002 * i;
  return x;
}

// S A S with s_i alternately s and 1/s (symmetric), or S A (rows); b = scaled A x_true.
CsrMatrix scaled(const CsrMatrix& base, double s, bool symmetric) {
  CsrMatrix a = base;
  auto f = [&](pamg::index_t i) { return i % 2 == 0 ? s : 1.0 / s; };
  for (pamg::index_t i = 0; i < a.rows; ++i)
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      a.val[k] *= symmetric ? f(i) * f(a.col[k]) : f(i);
  return a;
}

std::vector<double> times(const CsrMatrix& a, const std::vector<double>& x) {
  std::vector<double> y(a.rows, 0.0);
  for (pamg::index_t i = 0; i < a.rows; ++i) {
    long double s = 0;
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      s += static_cast<long double>(a.val[k]) * x[a.col[k]];
    y[i] = static_cast<double>(s);
  }
  return y;
}

double max_error(const std::vector<double>& x, const std::vector<double>& ref) {
  double e = 0;
  for (std::size_t i = 0; i < x.size(); ++i) e = std::max(e, std::abs(x[i] - ref[i]));
  return e;
}

}  // namespace

TEST(Equilibration, SymmetricallyScaledSpdMatrixIsScaledSymmetricallyAndConverges) {
  // s = 1e75: a_ii = 4e+150 and 4e-150, off-diagonals 1 or 1e+-150.
  const CsrMatrix base = pamg::gallery::poisson2d(100, 100);
  const CsrMatrix a = scaled(base, 1e75, true);
  ASSERT_TRUE(pamg::is_symmetric(a.view()));
  // x_true scaled back so that the solution has ordinary size: x = S^-1 x0.
  std::vector<double> x_true = field(a.rows);
  for (pamg::index_t i = 0; i < a.rows; ++i) x_true[i] *= i % 2 == 0 ? 1e-75 : 1e75;
  const std::vector<double> b = times(a, x_true);
  pamg::Solver solver(a.view());
  EXPECT_EQ(solver.equilibration(), Equilibration::symmetric);
  std::vector<double> x(a.rows, 0.0);
  const pamg::SolveReport r = solver.solve(b, x);
  ASSERT_TRUE(r.converged) << r.summary();
  const double truth = true_relative_residual(a, b, x);
  EXPECT_LE(truth, 1e-8);
  EXPECT_NEAR(r.relative_residual, truth, 1e-2 * truth + 1e-14);
  EXPECT_LT(r.iterations, 30) << r.summary();
  // Relative error per entry (the entries are 1e+-75 apart).
  double err = 0;
  for (pamg::index_t i = 0; i < a.rows; ++i)
    err = std::max(err, std::abs(x[i] - x_true[i]) / std::abs(x_true[i] == 0 ? 1.0 : x_true[i]));
  EXPECT_LT(err, 1e-3);
}

TEST(Equilibration, OrdinaryMatricesAndOneTinyDiagonalAreLeftUnscaled) {
  const CsrMatrix a = pamg::gallery::poisson2d(60, 60);
  EXPECT_EQ(pamg::Solver(a.view()).equilibration(), Equilibration::none);
  // Rows scaled by 1e9: a range of 1e18, below the default range of 1e20.
  EXPECT_EQ(pamg::Solver(scaled(a, 1e9, false).view()).equilibration(), Equilibration::none);
  // One diagonal of 1e-300 among rows whose largest entries are all 1 or 4: not a scaled row.
  CsrMatrix t = a;
  for (pamg::offset_t k = t.row_ptr[55]; k < t.row_ptr[56]; ++k)
    if (t.col[k] == 55) t.val[k] = 1e-300;
  EXPECT_EQ(pamg::Solver(t.view()).equilibration(), Equilibration::none);
  // The threshold is the Params member's.
  pamg::Params p;
  p.equilibration_range = 1e10;
  EXPECT_EQ(pamg::Solver(scaled(a, 1e9, false).view(), p).equilibration(), Equilibration::rows);
}

TEST(Equilibration, ForcedOnOrdinaryMatricesAndOtherPreconditionersStillConverges) {
  const CsrMatrix base = pamg::gallery::poisson2d(40, 40);
  const std::vector<double> x_true = field(base.rows);
  const CsrMatrix a = scaled(base, 1e150, false);
  const std::vector<double> b = times(a, x_true);
  for (auto kind : {Equilibration::symmetric, Equilibration::rows}) {
    pamg::Params p;
    p.equilibration = kind;
    const std::vector<double> bb = times(base, x_true);
    pamg::Solver s(base.view(), p);
    EXPECT_EQ(s.equilibration(), kind);
    std::vector<double> x(base.rows, 0.0);
    const pamg::SolveReport r = s.solve(bb, x);
    EXPECT_TRUE(r.converged) << r.summary();
    EXPECT_LE(true_relative_residual(base, bb, x), 1e-8);
  }
  for (auto pk : {pamg::PrecondKind::none, pamg::PrecondKind::direct}) {
    pamg::Params p;
    p.preconditioner = pk;
    pamg::Solver s(a.view(), p);
    EXPECT_EQ(s.equilibration(), Equilibration::rows);
    std::vector<double> x(a.rows, 0.0);
    const pamg::SolveReport r = s.solve(b, x);
    EXPECT_TRUE(r.converged) << to_string(pk) << ": " << r.summary();
    EXPECT_LE(true_relative_residual(a, b, x), 1e-8) << to_string(pk);
    EXPECT_LT(max_error(x, x_true), 1e-5) << to_string(pk);
    // matrix() is the caller's matrix, not the scaled one.
    EXPECT_EQ(s.matrix().val[0], a.val[0]);
  }
}

TEST(Equilibration, RefreshRescalesFromTheNewDiagonal) {
  const CsrMatrix base = pamg::gallery::poisson2d(100, 100);
  const std::vector<double> x_true = field(base.rows);
  pamg::Solver s(scaled(base, 1e150, false).view());
  ASSERT_EQ(s.equilibration(), Equilibration::rows);
  const CsrMatrix a2 = scaled(base, 1e-120, false);
  s.refresh(a2.view());
  const std::vector<double> b = times(a2, x_true);
  std::vector<double> x(base.rows, 0.0);
  const pamg::SolveReport r = s.solve(b, x);
  ASSERT_TRUE(r.converged) << r.summary();
  EXPECT_LE(true_relative_residual(a2, b, x), 1e-8);
  EXPECT_LT(max_error(x, x_true), 1e-4);
  EXPECT_THROW(s.refresh(pamg::gallery::poisson2d(10, 10).view()), pamg::Error);
}

TEST(Equilibration, NamesRoundTripAndUnknownNamesAreRefused) {
  for (auto e : {Equilibration::automatic, Equilibration::none, Equilibration::symmetric,
                 Equilibration::rows})
    EXPECT_EQ(pamg::parse_equilibration(pamg::to_string(e)), e);
  EXPECT_THROW(pamg::parse_equilibration("jacobi"), pamg::Error);
}
