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

namespace {
// A fixed diagonal preconditioner that is not a multiple of 1/a_ii, so that z, p and r differ.
class ScaledJacobi final : public pamg::Preconditioner {
 public:
  explicit ScaledJacobi(const pamg::CsrMatrix& a) : d_(a.rows) {
    for (pamg::index_t i = 0; i < a.rows; ++i)
      for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
        if (a.col[k] == i) d_[i] = (1.0 + 0.3 * std::sin(0.7 * i)) / a.val[k];
  }
  void apply(std::span<const double> r, std::span<double> z) override {
    for (std::size_t i = 0; i < r.size(); ++i) z[i] = d_[i] * r[i];
  }

 private:
  std::vector<double> d_;
};
}  // namespace

// FCG makes A z inside its update of the directions (krylov_cg.cpp), with no stored A z. Its
// iterates must be bitwise those of the recurrence written out with the separate product,
// the sequence the method had before (rows above kDotChunk: several chunks of the sums).
TEST(Krylov, FcgIsBitwiseTheRecurrenceWithASeparateProduct) {
  // Shifted (a_ii 4 -> 4.5) to converge within the iterations compared, not to the tolerance.
  pamg::CsrMatrix a = pamg::gallery::poisson2d(110, 100);
  for (pamg::index_t i = 0; i < a.rows; ++i)
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] == i) a.val[k] += 0.5;
  const std::size_t n = a.rows;
  ASSERT_GT(n, 2 * pamg::kDotChunk);
  ScaledJacobi m(a);
  const int iterations = 12;
  std::vector<double> b(n), x(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) b[i] = 1.0 + 0.5 * std::cos(0.013 * i);
  pamg::KrylovParams params;
  params.method = pamg::KrylovMethod::fcg;
  params.max_iterations = iterations;
  params.tolerance = 1e-14;
  pamg::SolveReport rep;
  pamg::krylov_solve(a.view(), m, b, x, params, rep);
  ASSERT_EQ(rep.iterations, iterations) << rep.summary();
  ASSERT_LT(rep.relative_residual, 0.5) << rep.summary();

  // The reference: FCG(1) with A z in its own vector.
  std::vector<double> xr(n, 0.0), r(b), z(n), p(n), q(n), az(n);
  m.apply(r, p);
  pamg::spmv(a.view(), p, q);
  double pq = pamg::dot(p, q), pr = pamg::dot(p, r);
  std::vector<double> history{pamg::norm2(r)};
  for (int it = 0; it < iterations; ++it) {
    const double alpha = pr / pq;
    double dx[2];
    pamg::axpy2_norms(alpha, p, 0.0, p, xr, dx);
    history.push_back(std::sqrt(pamg::axpy_norm2(-alpha, q, r)));
    m.apply(r, z);
    const double beta = -pamg::dot(z, q) / pq;
    pamg::spmv(a.view(), z, az);
    for (std::size_t i = 0; i < n; ++i) {
      p[i] = z[i] + beta * p[i];
      q[i] = az[i] + beta * q[i];
    }
    pq = pamg::dot(p, q);
    pr = pamg::dot(p, r);
  }
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(x[i], xr[i]) << "row " << i;
  ASSERT_EQ(rep.residual_history.size(), history.size());
  const double nb = pamg::norm2(b);
  for (std::size_t k = 0; k < history.size(); ++k)
    EXPECT_EQ(rep.residual_history[k], history[k] / nb) << "iteration " << k;
}
