#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "problems.hpp"
#include "pamg/krylov.hpp"
#include "pamg/vector_ops.hpp"

namespace {

pamg::SolveReport run(const pamg::CsrMatrix& a, pamg::KrylovMethod m, std::vector<double>& x,
                      int max_iter = 2000) {
  std::vector<double> b(a.rows, 1.0);
  x.assign(a.rows, 0.0);
  pamg::KrylovParams p;
  p.method = m;
  p.max_iterations = max_iter;
  p.stagnation_window = 1000;
  pamg::IdentityPreconditioner id;
  pamg::SolveReport r;
  pamg::krylov_solve(a.view(), id, b, x, p, r);
  return r;
}

}  // namespace

TEST(Krylov, EveryMethodSolvesPoissonUnpreconditioned) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(30, 30);
  for (auto m : {pamg::KrylovMethod::bicgstab, pamg::KrylovMethod::cg, pamg::KrylovMethod::fcg,
                 pamg::KrylovMethod::gcr}) {
    std::vector<double> x;
    const pamg::SolveReport r = run(a, m, x);
    EXPECT_TRUE(r.converged) << pamg::to_string(m) << ": " << r.summary();
    EXPECT_LE(r.relative_residual, 1e-8) << pamg::to_string(m);
    EXPECT_EQ(r.residual_history.size() >= 2, true);
    EXPECT_DOUBLE_EQ(r.residual_history.front(), 1.0);
  }
}

TEST(Krylov, EveryMethodStartsFromTheResidualOfANonzeroGuess) {
  // krylov_solve hands the method b - A x0 in the workspace (the method does not recompute it):
  // the history starts at ||b - A x0|| / ||b||, not at 1 (what starting from b would give), and
  // the solve converges to the same tolerance on the recomputed residual.
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(30, 30);
  const std::vector<double> b(a.rows, 1.0);
  std::vector<double> x0(a.rows), r(a.rows);
  for (pamg::index_t i = 0; i < a.rows; ++i) x0[i] = 20.0 + std::sin(0.37 * i);
  pamg::residual(a.view(), b, x0, r);
  const double start = pamg::norm2(r) / pamg::norm2(b);
  ASSERT_GT(start, 2.0);
  for (auto m : {pamg::KrylovMethod::bicgstab, pamg::KrylovMethod::cg, pamg::KrylovMethod::fcg,
                 pamg::KrylovMethod::gcr}) {
    std::vector<double> x = x0;
    pamg::KrylovParams p;
    p.method = m;
    p.max_iterations = 2000;
    p.stagnation_window = 1000;
    pamg::IdentityPreconditioner id;
    pamg::SolveReport rep;
    pamg::krylov_solve(a.view(), id, b, x, p, rep);
    EXPECT_TRUE(rep.converged) << pamg::to_string(m) << ": " << rep.summary();
    ASSERT_FALSE(rep.residual_history.empty());
    EXPECT_DOUBLE_EQ(rep.residual_history.front(), start) << pamg::to_string(m);
    pamg::residual(a.view(), b, x, r);
    EXPECT_LE(pamg::norm2(r) / pamg::norm2(b), 1e-8) << pamg::to_string(m);
  }
}

TEST(Krylov, CgIterationsMatchTheConditionNumberBound) {
  // CG on the 1D-like 2D Laplacian: iterations grow like sqrt(kappa) ~ n_x.
  std::vector<double> x;
  const int small = run(pamg::gallery::poisson2d(20, 20), pamg::KrylovMethod::cg, x).iterations;
  const int large = run(pamg::gallery::poisson2d(80, 80), pamg::KrylovMethod::cg, x).iterations;
  EXPECT_GT(large, 3 * small);
  EXPECT_LT(large, 5 * small);
}

TEST(Krylov, ReportsMaxIterations) {
  std::vector<double> x;
  const pamg::SolveReport r = run(pamg::gallery::poisson2d(40, 40), pamg::KrylovMethod::bicgstab, x, 3);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.reason, pamg::StopReason::max_iterations);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_GT(r.relative_residual, 1e-8);
}

TEST(Krylov, ReportsCgBreakdownOnAnIndefiniteMatrix) {
  pamg::CsrMatrix a = pamg::gallery::poisson2d(10, 10);
  for (pamg::index_t i = 0; i < a.rows; ++i)  // shift to -A: negative definite
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) a.val[k] = -a.val[k];
  std::vector<double> x;
  const pamg::SolveReport r = run(a, pamg::KrylovMethod::cg, x);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.reason, pamg::StopReason::breakdown);
}

TEST(Krylov, ReportsStagnationOnASingularSystem) {
  // A pure Neumann Laplacian with an inconsistent right-hand side has no solution.
  const pamg::CsrMatrix a = pamg::testing::neumann_laplacian(12);
  std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);
  pamg::KrylovParams p;
  p.method = pamg::KrylovMethod::gcr;
  p.stagnation_window = 30;
  pamg::IdentityPreconditioner id;
  pamg::SolveReport r;
  pamg::krylov_solve(a.view(), id, b, x, p, r);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.reason == pamg::StopReason::stagnation || r.reason == pamg::StopReason::breakdown)
      << pamg::to_string(r.reason);
}

TEST(Krylov, ZeroRightHandSideGivesZero) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(5, 5);
  std::vector<double> b(a.rows, 0.0), x(a.rows, 3.0);
  pamg::IdentityPreconditioner id;
  pamg::SolveReport r;
  pamg::krylov_solve(a.view(), id, b, x, {}, r);
  EXPECT_TRUE(r.converged);
  for (double v : x) EXPECT_EQ(v, 0.0);
}

TEST(Krylov, RejectsBadVectors) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(5, 5);
  pamg::IdentityPreconditioner id;
  pamg::SolveReport r;
  std::vector<double> b(a.rows, 1.0), x(a.rows + 1, 0.0);
  EXPECT_THROW(pamg::krylov_solve(a.view(), id, b, x, {}, r), pamg::Error);
  x.resize(a.rows);
  b[3] = std::numeric_limits<double>::quiet_NaN();
  try {
    pamg::krylov_solve(a.view(), id, b, x, {}, r);
    FAIL();
  } catch (const pamg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("right-hand side holds NaN"), std::string::npos);
  }
  b[3] = 1;
  x[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(pamg::krylov_solve(a.view(), id, b, x, {}, r), pamg::Error);
}

TEST(Krylov, NamesRoundTrip) {
  for (auto m : {pamg::KrylovMethod::bicgstab, pamg::KrylovMethod::cg, pamg::KrylovMethod::fcg,
                 pamg::KrylovMethod::gcr})
    EXPECT_EQ(pamg::parse_krylov(pamg::to_string(m)), m);
  EXPECT_THROW(pamg::parse_krylov("gmres"), pamg::Error);
  EXPECT_EQ(pamg::parse_precond("pa-amg"), pamg::PrecondKind::pa_amg);
  EXPECT_THROW(pamg::parse_precond("ilu"), pamg::Error);
}
