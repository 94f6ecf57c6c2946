// AggregationParams::exact_quality: the quality of whole aggregates (Napov & Notay 2012), the
// hierarchy's aggregates under it, and the BiCGSTAB iteration counts it keeps flat.
#include <gtest/gtest.h>

#include <omp.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/quality_aggregation.hpp"
#include "pamg/solver.hpp"

#include "problems.hpp"

namespace {

// Random M-matrices over 6 decades with a chain through the rows, excess on every 5th row.
pamg::CsrMatrix random_m_matrix(pamg::index_t n, std::uint64_t seed) {
  return pamg::testing::random_m_matrix(
      n, seed, {.u_min = 0.01, .chain = true, .excess_every = 5, .excess = 0.2});
}

// mu(G) from its definition, independently of the library's quotient construction:
// mu = sup_v v^T X v / v^T A_G v, X = M_G (I - P_G), M_G = 2 D_G. With A_G = U L U^T, a
// direction of A_G's kernel that X does not annihilate makes mu infinite; otherwise mu is the
// largest eigenvalue of L^{-1/2} U^T X U L^{-1/2} on the range of A_G.
double mu_by_definition(const Eigen::MatrixXd& ag, const Eigen::VectorXd& d) {
  const Eigen::Index m = d.size();
  const Eigen::VectorXd md = 2 * d;
  const Eigen::MatrixXd x =
      Eigen::MatrixXd(md.asDiagonal()) - md * md.transpose() / md.sum();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(ag);
  const double top = es.eigenvalues().cwiseAbs().maxCoeff();
  std::vector<Eigen::Index> range;
  for (Eigen::Index k = 0; k < m; ++k) {
    const double l = es.eigenvalues()(k);
    const Eigen::VectorXd u = es.eigenvectors().col(k);
    if (l < -1e-10 * top) return std::numeric_limits<double>::infinity();
    if (l <= 1e-10 * top) {
      if (u.dot(x * u) > 1e-9 * x.norm()) return std::numeric_limits<double>::infinity();
    } else {
      range.push_back(k);
    }
  }
  Eigen::MatrixXd b(m, static_cast<Eigen::Index>(range.size()));
  for (std::size_t r = 0; r < range.size(); ++r)
    b.col(static_cast<Eigen::Index>(r)) =
        es.eigenvectors().col(range[r]) / std::sqrt(es.eigenvalues()(range[r]));
  const Eigen::MatrixXd c = b.transpose() * x * b;
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c).eigenvalues().maxCoeff();
}

double entry(const pamg::CsrView& a, pamg::index_t i, pamg::index_t j) {
  for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
    if (a.col[k] == j) return a.val[k];
  return 0.0;
}

// A_G and D_G of the rows g of a (its symmetric part, couplings leaving g onto the diagonal).
void local_matrices(const pamg::CsrView& a, const std::vector<pamg::index_t>& g,
                    Eigen::MatrixXd& ag, Eigen::VectorXd& d) {
  const auto m = static_cast<Eigen::Index>(g.size());
  ag = Eigen::MatrixXd::Zero(m, m);
  d.resize(m);
  for (Eigen::Index p = 0; p < m; ++p) {
    const pamg::index_t i = g[p];
    d(p) = entry(a, i, i);
    double outside = 0, inside = 0;
    for (pamg::index_t j = 0; j < a.rows; ++j) {  // the symmetric part's row i
      if (j == i) continue;
      const double s = 0.5 * (entry(a, i, j) + entry(a, j, i));
      const auto q = std::find(g.begin(), g.end(), j);
      if (q == g.end())
        outside += s;
      else
        ag(p, q - g.begin()) = s, inside += s;
    }
    // (A_G)_ii = a_ii + sum_{k outside G} a_ik = t_i - sum_{j in G} a_ij, with the library's
    // convention that a negative row sum t_i (the symmetric part of upwind convection) is zero.
    const double t = d(p) + outside + inside;
    ag(p, p) = std::max(t, 0.0) - inside;
  }
}

// Every aggregate of every level of h (the composed passes) has mu below the bound.
int expect_aggregates_below(const pamg::Hierarchy& h, double bound) {
  int checked = 0;
  for (int k = 0; k + 1 < h.num_levels(); ++k) {
    const pamg::Level& l = h.level(k);
    for (pamg::index_t c = 0; c < l.to_coarse.count; ++c) {
      const std::vector<pamg::index_t> g(l.members.begin() + l.members_ptr[c],
                                         l.members.begin() + l.members_ptr[c + 1]);
      if (g.size() < 2) continue;
      Eigen::MatrixXd ag;
      Eigen::VectorXd d;
      local_matrices(l.a.view(), g, ag, d);
      EXPECT_LT(mu_by_definition(ag, d), bound) << "level " << k << ", aggregate " << c;
      ++checked;
    }
  }
  return checked;
}

double library_mu(const Eigen::MatrixXd& ag, const Eigen::VectorXd& d) {
  const Eigen::Index m = d.size();
  std::vector<double> a(m * m), dd(m), t(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    dd[i] = d(i);
    t[i] = ag.row(i).sum();
    for (Eigen::Index j = 0; j < m; ++j) a[i * m + j] = ag(i, j);
  }
  return pamg::aggregate_quality(a, dd, t);
}

}  // namespace

TEST(ExactQuality, MatchesTheDefinitionAndThePairFormula) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int finite = 0;
  for (int k = 0; k < 400; ++k) {
    const int m = 2 + k % 5;  // 2 .. 6 rows
    Eigen::MatrixXd ag = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd d(m);
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j)
        if (j == i + 1 || u(rng) < 0.4) ag(i, j) = ag(j, i) = -u(rng);  // connected (a chain)
    for (int i = 0; i < m; ++i) {
      const double t = k % 3 == 0 ? 0.0 : u(rng) * (i % 2);  // some zero row sums, some all zero
      ag(i, i) = t - (ag.row(i).sum() - ag(i, i));
      d(i) = ag(i, i) + u(rng);  // outside couplings: a_ii above (A_G)_ii
    }
    const double lib = library_mu(ag, d), def = mu_by_definition(ag, d);
    ASSERT_TRUE(std::isfinite(def)) << "case " << k;
    EXPECT_NEAR(lib, def, 1e-9 * def) << "case " << k << ", " << m << " rows";
    if (m == 2) {
      EXPECT_NEAR(lib, pamg::pair_quality(d(0), d(1), ag(0, 1), ag.row(0).sum(), ag.row(1).sum()),
                  1e-12 * lib);
    }
    ++finite;
  }
  EXPECT_EQ(finite, 400);
  // Lines of 4 along the strong direction of -u_xx - eps u_yy (interior: zero row sums): A_G is
  // the Neumann path Laplacian, lambda_1 = 2 - 2 cos(pi / 4), mu = 2 a_ii / lambda_1.
  const double eps = 1e-3, aii = 2 + 2 * eps;
  Eigen::MatrixXd line = Eigen::MatrixXd::Zero(4, 4);
  for (int i = 0; i < 3; ++i) line(i, i + 1) = line(i + 1, i) = -1;
  for (int i = 0; i < 4; ++i) line(i, i) = -line.row(i).sum();  // zero row sums
  EXPECT_NEAR(library_mu(line, Eigen::VectorXd::Constant(4, aii)),
              2 * aii / (2 - 2 * std::cos(M_PI / 4)), 1e-12);
  // 2 x 2 box of the 5-point Laplacian: A_G the 4-cycle Laplacian (eigenvalues 0, 2, 2, 4), mu = 8 / 2.
  Eigen::MatrixXd box = Eigen::MatrixXd::Zero(4, 4);
  const int ring[4] = {0, 1, 3, 2};
  for (int r = 0; r < 4; ++r) box(ring[r], ring[(r + 1) % 4]) = box(ring[(r + 1) % 4], ring[r]) = -1;
  box.diagonal().setConstant(2);
  EXPECT_NEAR(library_mu(box, Eigen::VectorXd::Constant(4, 4.0)), 4.0, 1e-12);
  // A disconnected aggregate (no coupling inside, zero row sums) is never formed.
  std::vector<double> apart = {0, 0, 0, 0}, dd = {1, 1}, tt = {0, 0};
  EXPECT_TRUE(std::isinf(pamg::aggregate_quality(apart, dd, tt)));
  const std::vector<double> three = {1, 1, 1};
  EXPECT_THROW(pamg::aggregate_quality(apart, three, tt), pamg::Error);
}

TEST(ExactQuality, EveryAggregateOfTheHierarchyIsBelowTheBound) {
  // Random M-matrices, anisotropic diffusion and (non-symmetric) convection-diffusion: every
  // aggregate of every level, of up to four rows, has its exact mu below kappa_bar. The first
  // pass must not have fallen back to plain pairing (which does not check quality).
  int checked = 0;
  for (const double bound : {6.5, 10.0}) {
    pamg::HierarchyParams p;
    p.aggregation.kind = pamg::AggregationKind::quality;
    p.aggregation.exact_quality = true;
    p.aggregation.quality_bound = bound;
    p.coarse_size = 50;
    std::vector<pamg::CsrMatrix> mats;
    for (std::uint64_t seed = 0; seed < 3; ++seed) mats.push_back(random_m_matrix(300, seed));
    mats.push_back(pamg::gallery::poisson2d(24, 24, 1e-3));
    mats.push_back(pamg::gallery::convection_diffusion2d(24, 24, 100));
    for (const pamg::CsrMatrix& a : mats) {
      const pamg::Hierarchy h(a.view(), p);
      for (const pamg::SetupPhase& ph : h.info().setup_profile)
        ASSERT_NE(ph.name, "quality_too_few_pairs");
      ASSERT_GT(h.num_levels(), 1);
      checked += expect_aggregates_below(h, bound);
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(ExactQuality, RejectsLinesOfFourKeepsBoxes) {
  // eps = 1e-3: the pair-matrix estimate accepts lines of 4 (mu 6.83); the exact check at
  // kappa_bar 6.5 keeps the pairs. 2D Poisson's 2 x 2 boxes (mu 4) pass it.
  pamg::HierarchyParams p;
  p.aggregation.kind = pamg::AggregationKind::quality;
  p.aggregation.quality_bound = 6.5;
  auto largest = [](const pamg::Hierarchy& h) {
    pamg::index_t most = 0;
    const pamg::Level& l = h.level(0);
    for (pamg::index_t c = 0; c < l.to_coarse.count; ++c)
      most = std::max(most, l.members_ptr[c + 1] - l.members_ptr[c]);
    return most;
  };
  const pamg::CsrMatrix aniso = pamg::gallery::poisson2d(64, 64, 1e-3);
  EXPECT_EQ(largest(pamg::Hierarchy(aniso.view(), p)), 4);  // estimate: lines of 4
  p.aggregation.exact_quality = true;
  EXPECT_EQ(largest(pamg::Hierarchy(aniso.view(), p)), 2);
  const pamg::CsrMatrix poisson = pamg::gallery::poisson2d(64, 64);
  const pamg::Hierarchy hp(poisson.view(), p);
  EXPECT_EQ(largest(hp), 4);
  EXPECT_LT(hp.level(1).a.rows, poisson.rows / 3);  // still about 4x per level
}

TEST(ExactQuality, BicgstabStaysFlatOnTheHardFamilies) {
  // Issue 12 item 2 at test size: BiCGSTAB around the fixed-coefficient cycle on exact-quality
  // aggregates (kappa_bar 6.5), 4x in n (80^2 -> 160^2). Measured 8 -> 10 (eps = 1e-3), 9 -> 10
  // (1e-2), 9 -> 11 (Pe = 100); plain pairing with the same cycle 12 -> 15, 12 -> 16, 12 -> 15
  // (docs/solver.md, "BiCGSTAB flatness, session 10", for 2.5e4 -> 4e5). Bounds: 1.3x + 1
  // iteration over the 4x, and at most 12 at 160^2 (which plain pairing misses).
  pamg::Params p;
  p.hierarchy.aggregation.kind = pamg::AggregationKind::quality;
  p.hierarchy.aggregation.exact_quality = true;
  p.hierarchy.aggregation.quality_bound = 6.5;
  p.cycle.fixed_coefficients = true;
  p.krylov.method = pamg::KrylovMethod::bicgstab;
  for (const char* family : {"aniso-1e-3", "aniso-1e-2", "convdiff-pe100"}) {
    int its[2];
    for (int s = 0; s < 2; ++s) {
      const pamg::index_t m = s == 0 ? 80 : 160;
      const std::string f = family;
      const pamg::CsrMatrix a = f == "aniso-1e-3"   ? pamg::gallery::poisson2d(m, m, 1e-3)
                                : f == "aniso-1e-2" ? pamg::gallery::poisson2d(m, m, 1e-2)
                                                    : pamg::gallery::convection_diffusion2d(m, m, 100);
      pamg::Solver solver(a.view(), p);
      std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);
      const pamg::SolveReport r = solver.solve(b, x);
      ASSERT_TRUE(r.converged) << family << " at " << m << "^2";
      its[s] = r.iterations;
    }
    EXPECT_LE(its[1], 1.3 * its[0] + 1) << family << ": " << its[0] << " -> " << its[1];
    EXPECT_LE(its[1], 12) << family;
  }
}

TEST(ExactQuality, SameAggregatesAtOneAndTwoThreads) {
  // The exact check runs inside the parallel blocks of the pairing (its scratch per thread).
  const pamg::CsrMatrix a = pamg::gallery::convection_diffusion2d(200, 200, 100);
  pamg::HierarchyParams p;
  p.aggregation.kind = pamg::AggregationKind::quality;
  p.aggregation.exact_quality = true;
  p.aggregation.quality_bound = 6.5;
  p.aggregation.block_rows = 8000;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const pamg::Hierarchy one(a.view(), p);
  omp_set_num_threads(2);
  const pamg::Hierarchy two(a.view(), p);
  omp_set_num_threads(saved);
  ASSERT_EQ(one.num_levels(), two.num_levels());
  for (int k = 0; k + 1 < one.num_levels(); ++k)
    EXPECT_EQ(one.level(k).to_coarse.aggregate, two.level(k).to_coarse.aggregate) << "level " << k;
}
