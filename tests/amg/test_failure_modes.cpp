// Solver failure modes (docs/solver.md, "Failure modes"): for each, what the user sees (the
// report's converged flag, reason and residual, or a pamg::Error, and the C API's return code)
// and that it is the truth: a converged report has a true residual ||b - A x|| / ||b||,
// recomputed here from the returned x, within the tolerance; an unconverged one says why and
// returns a finite x no worse than x0. No crash, no hang, no silent wrong answer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/io.hpp"
#include "pamg/pamg.h"
#include "pamg/solver.hpp"
#include "pamg/vector_ops.hpp"
#include "problems.hpp"

namespace {

// 100 x 100 grids: 10^4 rows, beyond the coarse-level bounds (2000 rows, 20 000 nonzeros), so
// that the AMG setup (aggregation, Galerkin sums, smoothers) runs and not only the direct
// solve of a one-level hierarchy.
constexpr pamg::index_t kSide = 100;

using pamg::CsrMatrix;
using pamg::SolveReport;
using pamg::StopReason;

using pamg::testing::true_relative_residual;

// Solves with the defaults (PA-AMG K-cycle + BiCGSTAB, 1e-8) and checks that the report is the
// truth. Returns the report.
SolveReport solve_and_check(const CsrMatrix& a, const std::vector<double>& b,
                            std::vector<double>& x, const pamg::Params& p = {}) {
  pamg::Solver s(a.view(), p);
  const std::vector<double> x0 = x;
  const SolveReport r = s.solve(b, x);
  // What the user sees, for docs/solver.md's table.
  std::printf("[ outcome  ] %s: %s\n", ::testing::UnitTest::GetInstance()->current_test_info()->name(),
              r.summary().c_str());
  for (double v : x) EXPECT_TRUE(std::isfinite(v)) << r.summary();
  const double truth = true_relative_residual(a, b, x);
  EXPECT_TRUE(std::isfinite(r.relative_residual)) << r.summary();
  // The report's residual is b - A x in double; this one in long double: they agree to the
  // round-off of b - A x.
  EXPECT_NEAR(r.relative_residual, truth, 1e-2 * truth + 1e-13) << r.summary();
  if (r.converged) {
    EXPECT_EQ(r.reason, StopReason::converged);
    EXPECT_LE(truth, p.krylov.tolerance) << r.summary();
  } else {
    EXPECT_NE(r.reason, StopReason::converged) << r.summary();
    EXPECT_LE(truth, true_relative_residual(a, b, x0) * (1 + 1e-12)) << "worse than x0";
  }
  return r;
}

std::vector<double> times(const CsrMatrix& a, const std::vector<double>& x) {
  std::vector<double> y(a.rows);
  pamg::spmv(a.view(), x, y);
  return y;
}

std::vector<double> smooth_field(pamg::index_t n) {
  std::vector<double> x(n);
  for (pamg::index_t i = 0; i < n; ++i) x[i] = std::sin(0.1 * i) + 0.01 * i;
  return x;
}

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const pamg::Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

// --- singular systems: the pure Neumann Laplacian (constants in the kernel) ----------------

TEST(FailureModes, NeumannWithACompatibleRightHandSideConvergesToASolution) {
  const CsrMatrix a = pamg::testing::neumann_laplacian(kSide);
  std::vector<double> b = times(a, smooth_field(a.rows));  // in the range: sums to zero
  std::vector<double> x(a.rows, 0.0);
  const SolveReport r = solve_and_check(a, b, x);
  EXPECT_TRUE(r.converged) << r.summary();
}

TEST(FailureModes, NeumannWithAnIncompatibleRightHandSideReportsThatItCannot) {
  const CsrMatrix a = pamg::testing::neumann_laplacian(kSide);
  std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);  // not orthogonal to the kernel
  pamg::Params p;
  p.krylov.max_iterations = 200;
  const SolveReport r = solve_and_check(a, b, x, p);
  EXPECT_FALSE(r.converged);
  // No solution exists: the least the residual can be is the part of b along the kernel,
  // here all of b (b is constant), so nothing below 1 - 1e-6 is reachable.
  EXPECT_GT(r.relative_residual, 0.5) << r.summary();
}

// --- indefinite and non-M-matrix systems -----------------------------------------------------

TEST(FailureModes, IndefiniteSystemEitherConvergesTrulyOrSaysWhy) {
  // -Laplacian - 0.5 I: positive diagonal, eigenvalues on both sides of zero.
  CsrMatrix a = pamg::gallery::poisson2d(kSide, kSide);
  for (pamg::index_t i = 0; i < a.rows; ++i)
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] == i) a.val[k] -= 0.5;
  std::vector<double> b = times(a, smooth_field(a.rows)), x(a.rows, 0.0);
  const SolveReport r = solve_and_check(a, b, x);
  RecordProperty("indefinite_reason", std::string(pamg::to_string(r.reason)));
}

TEST(FailureModes, PositiveOffDiagonalsConverge) {
  // A non-M-matrix: every third off-diagonal pair flipped to +, kept symmetric and diagonally
  // dominant (SPD), so a solution exists and must be found.
  CsrMatrix a = pamg::gallery::poisson2d(kSide, kSide);
  for (pamg::index_t i = 0; i < a.rows; ++i)
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const pamg::index_t j = a.col[k];
      if (j != i && (std::min(i, j) + std::max(i, j)) % 3 == 0) a.val[k] = -a.val[k];
    }
  ASSERT_TRUE(pamg::is_symmetric(a.view()));
  std::vector<double> b = times(a, smooth_field(a.rows)), x(a.rows, 0.0);
  const SolveReport r = solve_and_check(a, b, x);
  EXPECT_TRUE(r.converged) << r.summary();
}

// --- zero or tiny diagonal --------------------------------------------------------------------

TEST(FailureModes, ZeroDiagonalIsAnErrorNamingTheRow) {
  CsrMatrix a = pamg::gallery::poisson2d(10, 10);
  for (pamg::offset_t k = a.row_ptr[17]; k < a.row_ptr[18]; ++k)
    if (a.col[k] == 17) a.val[k] = 0.0;
  const std::string e = error_of([&] { pamg::Solver s(a.view()); });
  EXPECT_NE(e.find("row 17"), std::string::npos) << e;
  EXPECT_NE(e.find("not positive"), std::string::npos) << e;
  // The C API: NULL and the same message.
  EXPECT_EQ(pamg_solver_create(a.rows, a.row_ptr.data(), a.col.data(), a.val.data()), nullptr);
  EXPECT_NE(std::string(pamg_last_error()).find("row 17"), std::string::npos);
}

TEST(FailureModes, TinyDiagonalDoesNotBlowUpTheSetup) {
  // One row with a diagonal of 1e-300 against off-diagonals of -1: far from dominant.
  CsrMatrix a = pamg::gallery::poisson2d(kSide, kSide);
  for (pamg::offset_t k = a.row_ptr[55]; k < a.row_ptr[56]; ++k)
    if (a.col[k] == 55) a.val[k] = 1e-300;
  std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);
  pamg::Params p;
  p.krylov.max_iterations = 200;
  (void)solve_and_check(a, b, x, p);  // converged or not: the truth, finite x
}

// --- rows scaled by 1e+150 and 1e-150 --------------------------------------------------------

TEST(FailureModes, RowsScaledBy1e150ConvergeOnTheTrueResidual) {
  const CsrMatrix base = pamg::gallery::poisson2d(kSide, kSide);
  const std::vector<double> x_true = smooth_field(base.rows);
  const std::vector<double> b0 = times(base, x_true);
  for (double s : {1e150, 1e-150}) {
    // Alternate rows scaled by s and 1/s: a row equilibration away from the unscaled system,
    // whose solution is the same. Unequilibrated (Params::equilibration = none; measured in
    // docs/solver.md) s = 1e150 took 148 iterations and s = 1e-150 stopped with not_finite: the
    // K-cycle's inner products reach 1e308. The Solver detects the diagonal's range (10^300)
    // and divides each row by its diagonal; the solve must converge on the caller's residual.
    CsrMatrix a = base;
    std::vector<double> b = b0;
    for (pamg::index_t i = 0; i < a.rows; ++i) {
      const double f = i % 2 == 0 ? s : 1.0 / s;
      for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) a.val[k] *= f;
      b[i] *= f;
    }
    std::vector<double> x(a.rows, 0.0);
    pamg::Solver solver(a.view());
    EXPECT_EQ(solver.equilibration(), pamg::Equilibration::rows) << "scale " << s;
    EXPECT_GE(solver.hierarchy_info().levels.size(), 2u);
    for (const auto& level : solver.hierarchy_info().levels) EXPECT_GT(level.nnz, 0);
    const SolveReport r = solve_and_check(a, b, x);  // true residual recomputed from x
    ASSERT_TRUE(r.converged) << "scale " << s << ": " << r.summary();
    EXPECT_LE(true_relative_residual(a, b, x), 1e-8) << "scale " << s;
    EXPECT_LT(r.iterations, 30) << "scale " << s;  // an ordinary Poisson solve (6 unscaled)
    for (double h : r.residual_history) EXPECT_TRUE(std::isfinite(h)) << "scale " << s;
    double err = 0;
    for (pamg::index_t i = 0; i < a.rows; ++i) err = std::max(err, std::abs(x[i] - x_true[i]));
    EXPECT_LT(err, 1e-4) << "scale " << s;
    // Unequilibrated, the report stays the truth whatever it says.
    pamg::Params none;
    none.equilibration = pamg::Equilibration::none;
    std::vector<double> x2(a.rows, 0.0);
    const SolveReport r2 = solve_and_check(a, b, x2, none);
    for (double h : r2.residual_history) EXPECT_TRUE(std::isfinite(h)) << "scale " << s;
  }
}

// --- right-hand sides and initial guesses -----------------------------------------------------

TEST(FailureModes, ZeroRightHandSideGivesZeroAtOnce) {
  const CsrMatrix a = pamg::gallery::poisson2d(kSide, kSide);
  std::vector<double> b(a.rows, 0.0), x(a.rows, 7.0);
  pamg::Solver s(a.view());
  const SolveReport r = s.solve(b, x);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.relative_residual, 0.0);
  for (double v : x) EXPECT_EQ(v, 0.0);
}

TEST(FailureModes, NanOrInfInBOrX0IsAnErrorAndXIsUntouched) {
  const CsrMatrix a = pamg::gallery::poisson2d(10, 10);
  pamg::Solver s(a.view());
  pamg_solver* c = pamg_solver_create(a.rows, a.row_ptr.data(), a.col.data(), a.val.data());
  ASSERT_NE(c, nullptr) << pamg_last_error();
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    for (const char* where : {"b", "x0"}) {
      std::vector<double> b(a.rows, 1.0), x(a.rows, 0.25);
      (std::string(where) == "b" ? b : x)[13] = bad;
      const std::vector<double> x_before = x;
      const std::string e = error_of([&] { (void)s.solve(b, x); });
      EXPECT_NE(e.find(std::string(where) == "b" ? "right-hand side" : "initial guess"),
                std::string::npos) << e;
      EXPECT_EQ(0, std::memcmp(x.data(), x_before.data(), x.size() * sizeof(double)));  // bitwise
      // The C API: -1 (invalid argument) with a message naming the vector.
      int it = -1;
      double rel = -1;
      EXPECT_EQ(pamg_solver_solve(c, b.data(), x.data(), 1e-8, 100, &it, &rel), -1);
      EXPECT_NE(std::string(pamg_last_error()).find(std::string(where) == "b" ? "b holds" : "initial guess"),
                std::string::npos) << pamg_last_error();
    }
  }
  pamg_solver_destroy(c);
}

// --- sizes beyond 32-bit columns --------------------------------------------------------------

TEST(FailureModes, SizesBeyond32BitsAreClearErrorsWithoutWrapAround) {
  // The C API takes a 64-bit n: 2^31 rows cannot be indexed by the 32-bit columns.
  const std::int64_t row_ptr[1] = {0};
  EXPECT_EQ(pamg_solver_create(std::int64_t{1} << 31, row_ptr, nullptr, nullptr), nullptr);
  EXPECT_NE(std::string(pamg_last_error()).find("32-bit"), std::string::npos) << pamg_last_error();
  // A view claiming the largest 32-bit row count with a short row pointer: an error that
  // states the sizes (the message's rows + 1 must not wrap to a negative number).
  const std::vector<pamg::offset_t> rp = {0};
  const pamg::CsrView huge{std::numeric_limits<pamg::index_t>::max(),
                           std::numeric_limits<pamg::index_t>::max(), rp, {}, {}};
  const std::string e = error_of([&] { pamg::validate(huge); });
  EXPECT_NE(e.find("rows + 1 = 2147483648"), std::string::npos) << e;
  EXPECT_EQ(e.find("-2147483648"), std::string::npos) << e;
  // A Matrix Market size line beyond 32 bits: refused with the line, not wrapped.
  for (const char* size_line : {"3000000000 3000000000 1", "5 4294967297 1", "2147483648 1 1"}) {
    std::istringstream in(std::string("%%MatrixMarket matrix coordinate real general\n") +
                          size_line + "\n1 1 1.0\n");
    const std::string m = error_of([&] { (void)pamg::read_matrix_market(in, "big.mtx"); });
    EXPECT_NE(m.find("big.mtx"), std::string::npos) << size_line << ": " << m;
    EXPECT_NE(m.find("big.mtx:2:"), std::string::npos) << size_line << ": " << m;  // file:line
  }
}

// --- the smallest systems ----------------------------------------------------------------------

TEST(FailureModes, OneTwoAndThreeRowSystemsAreSolved) {
  for (pamg::index_t n : {1, 2, 3}) {
    const CsrMatrix a = pamg::gallery::poisson2d(n, 1);
    std::vector<double> x_true(n);
    for (pamg::index_t i = 0; i < n; ++i) x_true[i] = 1.0 + i;
    const std::vector<double> b = times(a, x_true);
    std::vector<double> x(n, 0.0);
    const SolveReport r = solve_and_check(a, b, x);
    EXPECT_TRUE(r.converged) << n << " rows: " << r.summary();
    for (pamg::index_t i = 0; i < n; ++i) EXPECT_NEAR(x[i], x_true[i], 1e-7) << n << " rows";
    // And through the C API (return 0).
    pamg_solver* c = pamg_solver_create(n, a.row_ptr.data(), a.col.data(), a.val.data());
    ASSERT_NE(c, nullptr) << pamg_last_error();
    std::vector<double> xc(n, 0.0);
    int it = -1;
    double rel = -1;
    EXPECT_EQ(pamg_solver_solve(c, b.data(), xc.data(), 1e-10, 50, &it, &rel), 0) << pamg_last_error();
    EXPECT_LE(rel, 1e-10);
    pamg_solver_destroy(c);
  }
}
