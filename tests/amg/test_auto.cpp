// PrecondKind::automatic and KrylovMethod::automatic: the choices of docs/solver.md,
// "Choice by size and kind".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/gallery.hpp"
#include "pamg/krylov.hpp"
#include "pamg/solver.hpp"
#include "pamg/vector_ops.hpp"

namespace {

double true_residual(const pamg::CsrMatrix& a, const std::vector<double>& b,
                     const std::vector<double>& x) {
  std::vector<double> r(b.size());
  pamg::residual(a.view(), b, x, r);
  return pamg::norm2(r) / pamg::norm2(b);
}

// The nonzeros per level of the hierarchy that a method and an aggregation kind build: two
// hierarchies with the same list came from the same aggregates.
std::vector<long long> level_nonzeros(const pamg::CsrMatrix& a, pamg::KrylovMethod method,
                                      pamg::AggregationKind kind, bool exact = false) {
  pamg::Params p;
  p.krylov.method = method;
  p.hierarchy.aggregation.kind = kind;
  p.hierarchy.aggregation.exact_quality = exact;
  p.hierarchy.coarse_size = 100;
  pamg::Solver s(a.view(), p);
  std::vector<long long> nnz;
  for (const auto& l : s.hierarchy_info().levels) nnz.push_back(l.nnz);
  return nnz;
}

}  // namespace

TEST(Auto, SmallMatricesGoUnpreconditionedLargeOnesToPaAmg) {
  pamg::Params p;
  p.preconditioner = pamg::PrecondKind::automatic;
  const pamg::CsrMatrix small = pamg::gallery::poisson2d(30, 30);  // 900 rows
  pamg::Solver s1(small.view(), p);
  EXPECT_EQ(s1.params().preconditioner, pamg::PrecondKind::none);
  const pamg::CsrMatrix large = pamg::gallery::poisson2d(60, 60);  // 3600 rows
  pamg::Solver s2(large.view(), p);
  EXPECT_EQ(s2.params().preconditioner, pamg::PrecondKind::pa_amg);
  EXPECT_GT(s2.hierarchy_info().levels.size(), 1u);
  for (auto* s : {&s1, &s2}) {
    const pamg::CsrView a = s->matrix();
    std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);
    const pamg::SolveReport r = s->solve(b, x);
    EXPECT_TRUE(r.converged) << r.summary();
  }
  EXPECT_LT(pamg::kAutoPrecondRows, 3600);
  EXPECT_GT(pamg::kAutoPrecondRows, 900);
}

TEST(Auto, KrylovAutoIsFcgOrFixedCoefficientBicgstabAroundTheKCycle) {
  // Symmetric: FCG (and quality pairing); non-symmetric: BiCGSTAB around the fixed-coefficient
  // cycle. Each must converge on the true residual, and its iterations and x must be those of
  // the method it stands for.
  for (const bool symmetric : {true, false}) {
    const pamg::CsrMatrix a = symmetric ? pamg::gallery::poisson2d(80, 80)
                                        : pamg::gallery::convection_diffusion2d(80, 80, 100);
    pamg::Params p;
    p.hierarchy.coarse_size = 100;
    p.krylov.method = pamg::KrylovMethod::automatic;
    pamg::Solver automatic(a.view(), p);
    p.krylov.method = symmetric ? pamg::KrylovMethod::fcg : pamg::KrylovMethod::bicgstab;
    // ... and the aggregation its rule picks (the next tests): quality pairing, with the exact
    // check for the non-symmetric matrix of 5 nonzeros per row.
    p.hierarchy.aggregation.kind = pamg::AggregationKind::quality;
    p.hierarchy.aggregation.exact_quality = !symmetric;
    p.cycle.fixed_coefficients = !symmetric;
    pamg::Solver explicit_choice(a.view(), p);
    std::vector<double> b(a.rows, 1.0), x1(a.rows, 0.0), x2(a.rows, 0.0);
    const pamg::SolveReport r1 = automatic.solve(b, x1);
    const pamg::SolveReport r2 = explicit_choice.solve(b, x2);
    EXPECT_TRUE(r1.converged) << r1.summary();
    EXPECT_LE(true_residual(a, b, x1), 1e-8);
    EXPECT_EQ(r1.iterations, r2.iterations) << (symmetric ? "fcg" : "bicgstab");
    EXPECT_EQ(x1, x2);
  }
}

TEST(Auto, NamesParse) {
  EXPECT_EQ(pamg::parse_precond("auto"), pamg::PrecondKind::automatic);
  EXPECT_EQ(pamg::parse_krylov("auto"), pamg::KrylovMethod::automatic);
}

// AggregationKind::automatic (the default): quality pairing for a symmetric matrix under the
// automatic method, quality pairing with the exact check for a non-symmetric one of narrow rows
// (the next test), plain pairing under any other method. Seen in the hierarchy: the same levels
// as the kind asked for explicitly, different from the other.
TEST(Auto, AggregationIsQualityForSymmetricMatricesUnderTheAutomaticMethod) {
  const auto levels = [](const pamg::CsrMatrix& a, pamg::KrylovMethod m, pamg::AggregationKind k,
                         bool exact = false) { return level_nonzeros(a, m, k, exact); };
  using K = pamg::AggregationKind;
  using M = pamg::KrylovMethod;
  EXPECT_EQ(pamg::AggregationParams{}.kind, K::automatic);
  const pamg::CsrMatrix sym = pamg::gallery::poisson3d(20, 20, 20);
  ASSERT_NE(levels(sym, M::fcg, K::quality), levels(sym, M::fcg, K::pairwise));
  EXPECT_EQ(levels(sym, M::automatic, K::automatic), levels(sym, M::fcg, K::quality));
  EXPECT_EQ(levels(sym, M::bicgstab, K::automatic), levels(sym, M::bicgstab, K::pairwise));
  const pamg::CsrMatrix nonsym = pamg::gallery::convection_diffusion2d(90, 90, 10);
  ASSERT_NE(levels(nonsym, M::gcr, K::quality, true), levels(nonsym, M::gcr, K::pairwise));
  EXPECT_EQ(levels(nonsym, M::automatic, K::automatic), levels(nonsym, M::gcr, K::quality, true));
  EXPECT_EQ(levels(nonsym, M::gcr, K::automatic), levels(nonsym, M::gcr, K::pairwise));
  EXPECT_EQ(pamg::parse_aggregation("auto"), K::automatic);
  EXPECT_EQ(pamg::to_string(K::automatic), "auto");
}

// The default since session 11: Params{} is `auto` in both choices, and a solve with it is the
// solve with both set to automatic explicitly (the same iterations and x).
TEST(Auto, IsTheDefault) {
  EXPECT_EQ(pamg::Params{}.preconditioner, pamg::PrecondKind::automatic);
  EXPECT_EQ(pamg::KrylovParams{}.method, pamg::KrylovMethod::automatic);
  EXPECT_EQ(pamg::AggregationParams{}.kind, pamg::AggregationKind::automatic);
  EXPECT_FALSE(pamg::CycleParams{}.line_smoother.has_value());
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(70, 70);
  pamg::Params p;
  pamg::Solver by_default(a.view(), p);
  EXPECT_EQ(by_default.params().preconditioner, pamg::PrecondKind::pa_amg);  // 4900 rows
  p.preconditioner = pamg::PrecondKind::pa_amg;
  p.krylov.method = pamg::KrylovMethod::fcg;
  p.hierarchy.aggregation.kind = pamg::AggregationKind::quality;
  p.cycle.line_smoother = true;
  pamg::Solver spelled_out(a.view(), p);
  std::vector<double> b(a.rows, 1.0), x1(a.rows, 0.0), x2(a.rows, 0.0);
  const pamg::SolveReport r1 = by_default.solve(b, x1);
  const pamg::SolveReport r2 = spelled_out.solve(b, x2);
  EXPECT_TRUE(r1.converged) << r1.summary();
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(x1, x2);
}

// The exact check under the automatic method goes by the width of the rows: a non-symmetric
// matrix of more than kAutoExactQualityRowNonzeros per row (here convection-diffusion with weak
// symmetric couplings at distance 2: 13 per row in the interior) is paired plainly, its 5-point
// part with the exact check (docs/solver.md, "Session 11": LSMPS and the tank lose with it).
TEST(Auto, ExactQualityOnlyForNarrowNonSymmetricRows) {
  const pamg::index_t m = 60, n = m * m;
  const pamg::CsrMatrix narrow = pamg::gallery::convection_diffusion2d(m, m, 10);
  std::vector<pamg::index_t> ri, ci;
  std::vector<double> v;
  const pamg::CsrView nv = narrow.view();
  for (pamg::index_t i = 0; i < n; ++i) {
    double diag = 0;
    for (pamg::offset_t k = nv.row_ptr[i]; k < nv.row_ptr[i + 1]; ++k) {
      ri.push_back(i), ci.push_back(nv.col[k]), v.push_back(nv.val[k]);
      if (nv.col[k] == i) diag = nv.val[k];
    }
    const pamg::index_t x = i % m, y = i / m;
    for (const auto& [dx, dy] : {std::pair{2, 0}, {-2, 0}, {0, 2}, {0, -2}, {1, 1}, {-1, -1},
                                {1, -1}, {-1, 1}}) {
      if (x + dx < 0 || x + dx >= m || y + dy < 0 || y + dy >= m) continue;
      const double w = 0.01 * diag;  // weak beside the 5-point couplings (about diag / 4)
      ri.push_back(i), ci.push_back((y + dy) * m + x + dx), v.push_back(-w);
      ri.push_back(i), ci.push_back(i), v.push_back(w);
    }
  }
  const pamg::CsrMatrix wide = pamg::from_triplets(n, n, ri, ci, v, pamg::Duplicates::sum);
  ASSERT_GT(static_cast<double>(wide.view().nnz()), pamg::kAutoExactQualityRowNonzeros * n);
  ASSERT_LE(static_cast<double>(narrow.view().nnz()), pamg::kAutoExactQualityRowNonzeros * n);
  ASSERT_FALSE(pamg::is_symmetric(wide.view()));
  const auto levels = [](const pamg::CsrMatrix& a, pamg::AggregationKind k, bool exact,
                         pamg::KrylovMethod method) { return level_nonzeros(a, method, k, exact); };
  using K = pamg::AggregationKind;
  using M = pamg::KrylovMethod;
  for (const pamg::CsrMatrix* a : {&narrow, &wide}) {
    ASSERT_NE(levels(*a, K::quality, true, M::bicgstab), levels(*a, K::pairwise, false, M::bicgstab));
  }
  EXPECT_EQ(levels(narrow, K::automatic, false, M::automatic),
            levels(narrow, K::quality, true, M::bicgstab));
  EXPECT_EQ(levels(wide, K::automatic, false, M::automatic),
            levels(wide, K::pairwise, false, M::bicgstab));
}

// Non-symmetric under the automatic method: BiCGSTAB around the fixed-coefficient cycle, which
// takes fewer iterations than the GCR(10) it replaced (each costs two cycles against one, so
// the time was measured: docs/solver.md, "Choice by size and kind").
TEST(Auto, NonSymmetricTakesFixedCoefficientBicgstabWithFewerIterationsThanGcr) {
  constexpr int kGcrRestart = 10;  // what `auto` ran before session 9 (AGMG's default restart)
  const pamg::CsrMatrix a = pamg::gallery::convection_diffusion2d(120, 120, 100);
  auto iterations = [&](pamg::KrylovMethod m, bool fixed, int restart) {
    pamg::Params p;
    p.hierarchy.coarse_size = 100;
    p.krylov.method = m;
    p.krylov.restart = restart;
    p.cycle.fixed_coefficients = fixed;
    pamg::Solver s(a.view(), p);
    std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);
    const pamg::SolveReport r = s.solve(b, x);
    EXPECT_TRUE(r.converged) << r.summary();
    EXPECT_LE(true_residual(a, b, x), 1e-8);
    return r.iterations;
  };
  using M = pamg::KrylovMethod;
  const int restart = pamg::KrylovParams{}.restart;
  const int automatic = iterations(M::automatic, false, restart);
  // (The automatic aggregation differs under the two methods: `auto` pairs this 5-point
  // matrix by quality with the exact check, explicit BiCGSTAB plainly; compared with GCR below.)
  EXPECT_LE(automatic, iterations(M::bicgstab, true, restart));
  const int gcr = iterations(M::gcr, false, kGcrRestart);
  std::printf("convection-diffusion 120 x 120: auto %d, GCR(%d) %d\n", automatic,
              kGcrRestart, gcr);
  EXPECT_LE(automatic * 3, gcr * 2);  // measured 15 against 25
}

// A small matrix that unpreconditioned BiCGSTAB cannot solve (coefficient jumps of 10^4 on
// 39 x 39: no convergence in 500 iterations) makes --precond auto set up PA-AMG and solve again.
TEST(Auto, UnconvergedUnpreconditionedSolveFallsBackToPaAmg) {
  const pamg::CsrMatrix a = pamg::gallery::jump_poisson2d(39, 39, 1e4);
  ASSERT_LT(a.rows, pamg::kAutoPrecondRows);
  std::vector<double> b(a.rows, 1.0);
  pamg::Params p;
  p.preconditioner = pamg::PrecondKind::none;
  {
    pamg::Solver none(a.view(), p);
    std::vector<double> x(a.rows, 0.0);
    ASSERT_FALSE(none.solve(b, x).converged);  // the case the fallback is for
  }
  p.preconditioner = pamg::PrecondKind::automatic;
  pamg::Solver s(a.view(), p);
  EXPECT_EQ(s.params().preconditioner, pamg::PrecondKind::none);
  std::vector<double> x(a.rows, 0.0);
  const pamg::SolveReport r = s.solve(b, x);
  EXPECT_TRUE(r.converged) << r.summary();
  EXPECT_LE(true_residual(a, b, x), 1e-8);
  EXPECT_EQ(s.params().preconditioner, pamg::PrecondKind::pa_amg);
  s.refresh(a.view());  // later setups go to PA-AMG directly
  EXPECT_EQ(s.params().preconditioner, pamg::PrecondKind::pa_amg);
}
