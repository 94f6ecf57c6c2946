#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/quality_aggregation.hpp"

#include "problems.hpp"

namespace {

// Random M-matrices over 9 decades, excess on every 7th row (problems.hpp's defaults).
pamg::CsrMatrix random_m_matrix(pamg::index_t n, std::uint64_t seed) {
  return pamg::testing::random_m_matrix(n, seed);
}

double entry(const pamg::CsrView& a, pamg::index_t i, pamg::index_t j) {
  for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
    if (a.col[k] == j) return a.val[k];
  return 0.0;
}

// mu({i, j}) from its definition (Napov & Notay 2012), not from the closed form: the largest
// eigenvalue of A_G^{-1} M_G (I - P_G), with A_G the 2x2 block of the symmetric matrix with the
// couplings leaving the pair moved onto the diagonal (given here as the row sums t), M_G = 2 D_G
// and P_G the M_G-orthogonal projector onto the constant. M_G (I - P_G) has rank one, so the
// largest eigenvalue is the trace of A_G^{-1} M_G (I - P_G).
// A negative row sum counts as zero (as in the library: documented there).
double quality_by_definition(double aii, double ajj, double aij, double ti, double tj) {
  ti = std::max(ti, 0.0), tj = std::max(tj, 0.0);
  // A zero row sum computed in floating point is a few ulps off zero, which would leave det as
  // the difference of two nearly equal numbers: rounding zeros are zeros here.
  if (ti < 1e-12 * aii) ti = 0;
  if (tj < 1e-12 * ajj) tj = 0;
  const double g11 = ti - aij, g22 = tj - aij, g12 = aij;  // A_G
  const double det = g11 * g22 - g12 * g12;
  const double m1 = 2 * aii, m2 = 2 * ajj;
  // M (I - P) = M - M 1 1^T M / (1^T M 1)
  const double s = m1 + m2;
  const double x11 = m1 - m1 * m1 / s, x22 = m2 - m2 * m2 / s, x12 = -m1 * m2 / s;
  // Zero row sums: A_G = g11 e e^T is singular on the constant, which X also annihilates;
  // with the pseudo-inverse A_G^+ = e e^T / (4 g11), trace(A_G^+ X) = x11 / g11.
  if (ti == 0 && tj == 0 && g11 > 0) return x11 / g11;
  if (!(det > 0 && g11 > 0)) return std::numeric_limits<double>::infinity();
  // trace(A_G^{-1} X), A_G^{-1} = [g22, -g12; -g12, g11] / det
  return (g22 * x11 - g12 * x12 - g12 * x12 + g11 * x22) / det;
}

// Every pair of `agg` on matrix a (row sums t) has quality below the bound.
void expect_pairs_below(const pamg::CsrView& a, const pamg::Aggregates& agg,
                        const std::vector<double>& t, double bound, int& pairs) {
  std::vector<std::vector<pamg::index_t>> members(agg.count);
  for (pamg::index_t i = 0; i < a.rows; ++i)
    if (agg.aggregate[i] >= 0) members[agg.aggregate[i]].push_back(i);
  for (const auto& m : members) {
    ASSERT_GE(m.size(), 1u);
    ASSERT_LE(m.size(), 2u);
    if (m.size() < 2) continue;
    const pamg::index_t i = m[0], j = m[1];
    const double aij = 0.5 * (entry(a, i, j) + entry(a, j, i));
    const double mu = quality_by_definition(entry(a, i, i), entry(a, j, j), aij, t[i], t[j]);
    EXPECT_LT(mu, bound) << "pair " << i << ", " << j;
    ++pairs;
  }
}

}  // namespace

TEST(QualityAggregation, ClosedFormMatchesTheDefinition) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const double aij = -u(rng), ti = u(rng) * (k % 3 == 0 ? 0 : 1), tj = u(rng);
    const double aii = ti - aij + u(rng), ajj = tj - aij + u(rng);
    const double closed = pamg::pair_quality(aii, ajj, aij, ti, tj);
    const double defined = quality_by_definition(aii, ajj, aij, ti, tj);
    if (std::isinf(defined)) continue;  // singular A_G: checked below
    EXPECT_NEAR(closed, defined, 1e-10 * defined) << "case " << k;
  }
  // 5-point Laplacian, interior pair (zero row sums): mu = 2 (1/4 + 1/4)^{-1} / 1 = 4.
  EXPECT_DOUBLE_EQ(pamg::pair_quality(4, 4, -1, 0, 0), 4.0);
  // Anisotropy eps: the weak pair has mu = 2 (2 + 2 eps) / 2 / eps, far above kappa_bar.
  EXPECT_NEAR(pamg::pair_quality(2.002, 2.002, -1e-3, 0, 0), 2002, 1e-9);
  // No positive definite A_G: never a pair.
  EXPECT_TRUE(std::isinf(pamg::pair_quality(1, 1, 0.5, 0, 0)));
  // Negative row sums count as zero.
  EXPECT_DOUBLE_EQ(pamg::pair_quality(1, 1, -0.5, -0.1, -0.1),
                   pamg::pair_quality(1, 1, -0.5, 0, 0));
  EXPECT_TRUE(std::isinf(pamg::pair_quality(-1, 1, -0.5, 0, 0)));
}

TEST(QualityAggregation, EveryAcceptedPairIsBelowTheBound) {
  int pairs = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const pamg::CsrMatrix a = random_m_matrix(400, seed);
    pamg::AggregationParams p;
    p.quality_bound = seed % 2 == 0 ? 10.0 : 4.0;
    const std::vector<double> t = pamg::symmetric_row_sums(a.view(), true);
    const pamg::Aggregates first = pamg::quality_aggregation(a.view(), p, true, true, t);
    expect_pairs_below(a.view(), first, t, p.quality_bound, pairs);
    // Second pass: on the pair matrix, with the row sums of the fine level summed over pairs.
    const pamg::CsrMatrix a1 = pamg::galerkin(a.view(), first);
    const std::vector<double> t1 = pamg::aggregate_sums(first, t);
    const pamg::Aggregates second = pamg::quality_aggregation(a1.view(), p, false, true, t1);
    expect_pairs_below(a1.view(), second, t1, p.quality_bound, pairs);
  }
  EXPECT_GT(pairs, 1000);  // the bound is not met by pairing nothing
}

TEST(QualityAggregation, NonSymmetricPairsUseTheSymmetricPart) {
  // Upwind convection-diffusion: A is not symmetric; the quality is that of (A + A^T)/2.
  const pamg::CsrMatrix a = pamg::gallery::convection_diffusion2d(40, 40, 100);
  ASSERT_FALSE(pamg::is_symmetric(a.view()));
  pamg::AggregationParams p;
  const std::vector<double> t = pamg::symmetric_row_sums(a.view(), false);
  const pamg::Aggregates agg = pamg::quality_aggregation(a.view(), p, true, false, t);
  int pairs = 0;
  expect_pairs_below(a.view(), agg, t, p.quality_bound, pairs);
  EXPECT_GT(pairs, a.rows / 4);
}

TEST(QualityAggregation, WeakAnisotropicCouplingsNeverPair) {
  const pamg::index_t nx = 30;
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(nx, nx, 1e-3);
  const std::vector<double> t = pamg::symmetric_row_sums(a.view(), true);
  const pamg::Aggregates agg = pamg::quality_aggregation(a.view(), {}, true, true, t);
  for (pamg::index_t i = 0; i + nx < a.rows; ++i)
    EXPECT_NE(agg.aggregate[i], agg.aggregate[i + nx]) << "row " << i;
  EXPECT_LT(agg.count, a.rows * 0.55);  // the strong direction pairs nearly everything
}

TEST(QualityAggregation, BlocksGiveTheSameAggregatesAtOneAndTwoThreads) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(300, 300, 0.4, 7);
  pamg::AggregationParams p;
  p.block_rows = 20000;
  const std::vector<double> t = pamg::symmetric_row_sums(a.view(), true);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const pamg::Aggregates one = pamg::quality_aggregation(a.view(), p, true, true, t);
  omp_set_num_threads(2);
  const pamg::Aggregates two = pamg::quality_aggregation(a.view(), p, true, true, t);
  omp_set_num_threads(saved);
  EXPECT_EQ(one.count, two.count);
  EXPECT_EQ(one.aggregate, two.aggregate);
  const std::vector<pamg::index_t> starts = pamg::pairing_block_starts(a.view(), p.block_rows);
  auto block = [&](pamg::index_t i) {
    return std::upper_bound(starts.begin(), starts.end(), i) - starts.begin();
  };
  for (pamg::index_t i = 0; i < a.rows; ++i)
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      if (one.aggregate[i] == one.aggregate[a.col[k]]) {
        EXPECT_EQ(block(i), block(a.col[k])) << "pair across a block edge";
      }
    }
}

TEST(QualityAggregation, HierarchyUsesIt) {
  // The same matrix aggregates differently, and the option is checked.
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(100, 100, 0.4, 3);
  pamg::HierarchyParams p;
  p.aggregation.kind = pamg::AggregationKind::quality;
  const pamg::Hierarchy hq(a.view(), p);
  p.aggregation.kind = pamg::AggregationKind::pairwise;
  const pamg::Hierarchy hp(a.view(), p);
  ASSERT_GT(hq.num_levels(), 1);
  EXPECT_NE(hq.level(0).to_coarse.aggregate, hp.level(0).to_coarse.aggregate);
  p.aggregation.kind = pamg::AggregationKind::quality;
  p.aggregation.quality_bound = 0;
  EXPECT_THROW(pamg::Hierarchy(a.view(), p), pamg::Error);
  EXPECT_EQ(pamg::parse_aggregation("quality"), pamg::AggregationKind::quality);
  EXPECT_THROW(pamg::parse_aggregation("best"), pamg::Error);
}

TEST(QualityAggregation, RejectsWrongRowSums) {
  const pamg::CsrMatrix a = pamg::gallery::poisson2d(5, 5);
  std::vector<double> t(3, 0.0);
  EXPECT_THROW(pamg::quality_aggregation(a.view(), {}, true, true, t), pamg::Error);
}

TEST(QualityAggregation, WideStencilFallsBackToPlainPairing) {
  // 24 equal neighbours (a 5 x 5 stencil): every pair has mu = 2 * 24 / 2 / 1 = 24 > 10, so
  // no pair meets the bound; the pass is redone by plain pairing and the hierarchy coarsens.
  const pamg::index_t nx = 60, n = nx * nx;
  std::vector<pamg::index_t> ri, ci;
  std::vector<double> v;
  for (pamg::index_t y = 0; y < nx; ++y)
    for (pamg::index_t x = 0; x < nx; ++x) {
      const pamg::index_t i = y * nx + x;
      ri.push_back(i), ci.push_back(i), v.push_back(24.0 + 1e-3);
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          if ((dx == 0 && dy == 0) || x + dx < 0 || x + dx >= nx || y + dy < 0 || y + dy >= nx)
            continue;
          ri.push_back(i), ci.push_back((y + dy) * nx + x + dx), v.push_back(-1.0);
        }
    }
  const pamg::CsrMatrix a = pamg::from_triplets(n, n, ri, ci, v, pamg::Duplicates::sum);
  const std::vector<double> t = pamg::symmetric_row_sums(a.view(), true);
  const pamg::Aggregates alone = pamg::quality_aggregation(a.view(), {}, true, true, t);
  EXPECT_GT(alone.count, n * 0.9);  // only near the boundary, with fewer neighbours, do pairs form
  pamg::HierarchyParams p;
  p.aggregation.kind = pamg::AggregationKind::quality;
  p.coarse_size = 100;
  const pamg::Hierarchy h(a.view(), p);
  ASSERT_GT(h.num_levels(), 1);
  EXPECT_LT(h.level(1).a.rows, n / 3);
}

TEST(QualityAggregation, SlowQualityCoarseningFallsBackToPlainPairingEverywhere) {
  // The MPS 3D stencil on a cubic lattice (weights re/r - 1 for r < re = 2.1 l0: 32 neighbours
  // at distances 1, sqrt 2, sqrt 3 and 2, zero row sums but for the outer layer), each pair's
  // weight varied by up to +-40 % (a hash of the pair, as a jittered layout varies them): the
  // quality pass pairs only part of the rows (here 1.40; the suite's MPS 3D: 1.31-1.35), below
  // quality_min_ratio = 1.5, so that pass and every later pass of every level pair plainly and
  // the hierarchy is the plain-pairing one.
  const pamg::index_t m = 16, n = m * m * m;
  const double re = 2.1, spread = 0.4;
  std::vector<pamg::index_t> ri, ci;
  std::vector<double> v;
  for (pamg::index_t z = 0; z < m; ++z)
    for (pamg::index_t y = 0; y < m; ++y)
      for (pamg::index_t x = 0; x < m; ++x) {
        const pamg::index_t i = (z * m + y) * m + x;
        double diag = 0;
        for (int dz = -2; dz <= 2; ++dz)
          for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) {
              const double r = std::sqrt(double(dx * dx + dy * dy + dz * dz));
              if (r == 0 || r >= re) continue;
              const pamg::index_t X = x + dx, Y = y + dy, Z = z + dz;
              const pamg::index_t j = (Z * m + Y) * m + X;  // outside the lattice: hashed only
              const unsigned h = static_cast<unsigned>(std::min(i, j)) * 2654435761u ^
                                 static_cast<unsigned>(std::max(i, j)) * 40503u;
              const double w = (re / r - 1) * (1 + spread * ((h % 1000) / 500.0 - 1));
              diag += w;  // neighbours outside the lattice: Dirichlet
              if (X < 0 || X >= m || Y < 0 || Y >= m || Z < 0 || Z >= m) continue;
              ri.push_back(i), ci.push_back(j), v.push_back(-w);
            }
        ri.push_back(i), ci.push_back(i), v.push_back(diag);
      }
  const pamg::CsrMatrix a = pamg::from_triplets(n, n, ri, ci, v, pamg::Duplicates::sum);
  const std::vector<double> t = pamg::symmetric_row_sums(a.view(), true);
  const pamg::Aggregates alone = pamg::quality_aggregation(a.view(), {}, true, true, t);
  const double ratio = double(n) / alone.count;
  EXPECT_GT(ratio, 1.25);  // above the old bound, which kept it
  EXPECT_LT(ratio, pamg::AggregationParams{}.quality_min_ratio);
  pamg::HierarchyParams p;
  p.coarse_size = 100;
  p.aggregation.kind = pamg::AggregationKind::quality;
  const pamg::Hierarchy hq(a.view(), p);
  p.aggregation.kind = pamg::AggregationKind::pairwise;
  const pamg::Hierarchy hp(a.view(), p);
  ASSERT_GT(hp.num_levels(), 2);
  ASSERT_EQ(hq.num_levels(), hp.num_levels());
  for (int k = 0; k + 1 < hp.num_levels(); ++k)
    EXPECT_EQ(hq.level(k).to_coarse.aggregate, hp.level(k).to_coarse.aggregate) << "level " << k;
}

namespace {

// A particle-like symmetric matrix on an nx x nx grid: each row coupled to the 12 neighbours
// within distance 2 (13 entries a row, as the seed's MPS rows: Galerkin's dense kernel),
// weights perturbed symmetrically; zero row sums up to rounding (whose sign is a coin toss),
// an excess on every 11th row and every 97th row strongly dominant (left out of aggregation).
pamg::CsrMatrix disk_matrix(pamg::index_t nx, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const pamg::index_t n = nx * nx;
  std::vector<pamg::index_t> ri, ci;
  std::vector<double> v, diag(static_cast<std::size_t>(n), 0.0);
  const int offsets[6][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}, {2, 0}, {0, 2}};  // one of each +-
  for (pamg::index_t y = 0; y < nx; ++y)
    for (pamg::index_t x = 0; x < nx; ++x)
      for (const auto& o : offsets) {
        const pamg::index_t xx = x + o[0], yy = y + o[1];
        if (xx < 0 || xx >= nx || yy < 0 || yy >= nx) continue;
        const pamg::index_t i = y * nx + x, j = yy * nx + xx;
        const double w = -(0.5 + u(rng)) / (o[0] * o[0] + o[1] * o[1]);
        ri.insert(ri.end(), {i, j}), ci.insert(ci.end(), {j, i}), v.insert(v.end(), {w, w});
        diag[i] -= w, diag[j] -= w;
      }
  for (pamg::index_t i = 0; i < n; ++i) {
    const double excess = i % 97 == 0 ? 10.0 * diag[i] : i % 11 == 0 ? 0.1 * diag[i] : 0.0;
    ri.push_back(i), ci.push_back(i), v.push_back(diag[i] + excess);
  }
  return pamg::from_triplets(n, n, ri, ci, v, pamg::Duplicates::sum);
}

}  // namespace

TEST(QualityAggregation, PassWithItsOwnRowSumsIsThePassWithSymmetricRowSums) {
  // quality_aggregation_with_sums makes the row sums in its scan of the rows: the same sums to
  // the last bit and the same aggregates, at 1 and 2 threads, in blocks and without.
  const pamg::CsrMatrix a = disk_matrix(330, 5);  // 108 900 rows: past the parallel threshold
  const std::vector<double> t = pamg::symmetric_row_sums(a.view(), true);
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2})
    for (pamg::index_t block_rows : {0, 30000}) {
      SCOPED_TRACE(threads * 1000000 + block_rows);
      omp_set_num_threads(threads);
      pamg::AggregationParams p;
      p.block_rows = block_rows;
      const pamg::Aggregates want = pamg::quality_aggregation(a.view(), p, true, true, t);
      std::vector<double> sums;
      const pamg::Aggregates got = pamg::quality_aggregation_with_sums(a.view(), p, true, sums);
      EXPECT_EQ(got.count, want.count);
      EXPECT_EQ(got.aggregate, want.aggregate);
      ASSERT_EQ(sums.size(), t.size());
      EXPECT_EQ(0, std::memcmp(sums.data(), t.data(), t.size() * sizeof(double)));
    }
  omp_set_num_threads(saved);
}

TEST(QualityAggregation, HierarchyPassesAreThoseOfThePublicSteps) {
  // Hierarchy::build pairs a symmetric level's first pass with the row sums made in its own scan
  // (quality_aggregation_with_sums): the aggregates and the level matrix must be those of the
  // public steps (symmetric_row_sums, quality_aggregation, galerkin, aggregate_sums) bit for
  // bit, at 1 and 2 threads. Some rows are left out (strongly dominant).
  const pamg::CsrMatrix a = disk_matrix(330, 9);
  pamg::AggregationParams p;
  const std::vector<double> t = pamg::symmetric_row_sums(a.view(), true);
  const pamg::Aggregates first = pamg::quality_aggregation(a.view(), p, true, true, t);
  int left_out = 0;
  for (pamg::index_t c : first.aggregate) left_out += c < 0;
  EXPECT_GT(left_out, 1000);
  const pamg::CsrMatrix pairs = pamg::galerkin(a.view(), first);
  const pamg::Aggregates second =
      pamg::quality_aggregation(pairs.view(), p, false, true, pamg::aggregate_sums(first, t));
  const pamg::CsrMatrix quads = pamg::galerkin(pairs.view(), second);
  pamg::HierarchyParams hp;
  hp.aggregation.kind = pamg::AggregationKind::quality;
  hp.coarse_numbering = pamg::CoarseNumbering::first_row;
  hp.symmetry = pamg::Symmetry::symmetric;
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    omp_set_num_threads(threads);
    const pamg::Hierarchy h(a.view(), hp);
    ASSERT_GE(h.num_levels(), 2);
    const auto& passes = h.level(0).passes;
    ASSERT_EQ(passes.size(), 2u);
    EXPECT_EQ(pamg::aggregates_hash(passes[0]), pamg::aggregates_hash(first));
    EXPECT_EQ(pamg::aggregates_hash(passes[1]), pamg::aggregates_hash(second));
    const pamg::CsrMatrix& coarse = h.level(1).a;
    EXPECT_EQ(coarse.row_ptr, quads.row_ptr);
    EXPECT_EQ(coarse.col, quads.col);
    ASSERT_EQ(coarse.val.size(), quads.val.size());
    EXPECT_EQ(0, std::memcmp(coarse.val.data(), quads.val.data(), quads.val.size() * 8));
  }
  omp_set_num_threads(saved);
}
