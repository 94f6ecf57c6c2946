// The fused kernels of the K-cycle against the unfused sequences they replace, and the fused
// cycle against the unfused one (KCycle::set_fused(false)): the same results to rounding and
// the same iterations.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "pamg/cycle_kernels.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/krylov.hpp"
#include "pamg/vector_ops.hpp"
#include "problems.hpp"

namespace {

using pamg::index_t;
using pamg::offset_t;

using pamg::testing::random_vector;

// A random sparse matrix, sorted rows, a dominant positive diagonal; `symmetric_pattern` false
// gives one-sided couplings too. Columns mostly near the row (as in a banded ordering), some far.
pamg::CsrMatrix random_csr(index_t n, unsigned seed, bool symmetric_pattern) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> near(-12, 12), count(1, 8);
  std::uniform_int_distribution<index_t> far(0, n - 1);
  std::uniform_real_distribution<double> val(-1.0, 0.2);
  std::vector<std::vector<std::pair<index_t, double>>> rows(n);
  auto add = [&](index_t i, index_t j, double v) {
    for (auto& e : rows[i])
      if (e.first == j) return;
    rows[i].push_back({j, v});
  };
  for (index_t i = 0; i < n; ++i) {
    const int m = count(rng);
    for (int e = 0; e < m; ++e) {
      index_t j = e == 0 && rng() % 4 == 0 ? far(rng) : std::clamp<index_t>(i + near(rng), 0, n - 1);
      if (j == i) continue;
      const double v = val(rng);
      add(i, j, v);
      if (symmetric_pattern) add(j, i, v);
    }
  }
  pamg::CsrMatrix a;
  a.rows = a.cols = n;  // row_ptr starts as {0}
  for (index_t i = 0; i < n; ++i) {
    double off = 0;
    for (auto& e : rows[i]) off += std::abs(e.second);
    rows[i].push_back({i, off + 0.5 + 0.01 * (i % 7)});
    std::sort(rows[i].begin(), rows[i].end());
    for (auto& e : rows[i]) {
      a.col.push_back(e.first);
      a.val.push_back(e.second);
    }
    a.row_ptr.push_back(static_cast<offset_t>(a.col.size()));
  }
  return a;
}

struct RandomAggregates {
  std::vector<index_t> aggregate, members_ptr, members;
  index_t count = 0;
};
// Random aggregates of 1 to 5 rows (members in ascending row order, as Level::members), about a
// tenth of the rows in none.
RandomAggregates random_aggregates(index_t n, unsigned seed) {
  std::mt19937 rng(seed);
  RandomAggregates g;
  g.aggregate.assign(n, -1);
  std::vector<index_t> order(n);
  for (index_t i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  std::size_t p = 0;
  while (p < order.size()) {
    const std::size_t size = 1 + rng() % 5;
    const bool none = rng() % 10 == 0;
    for (std::size_t q = 0; q < size && p < order.size(); ++q, ++p)
      g.aggregate[order[p]] = none ? -1 : g.count;
    if (!none) ++g.count;
  }
  g.members_ptr.assign(g.count + 1, 0);
  for (index_t i = 0; i < n; ++i)
    if (g.aggregate[i] >= 0) ++g.members_ptr[g.aggregate[i] + 1];
  for (index_t c = 0; c < g.count; ++c) g.members_ptr[c + 1] += g.members_ptr[c];
  g.members.resize(g.members_ptr[g.count]);
  std::vector<index_t> next(g.members_ptr.begin(), g.members_ptr.end() - 1);
  for (index_t i = 0; i < n; ++i)
    if (g.aggregate[i] >= 0) g.members[next[g.aggregate[i]]++] = i;
  return g;
}

std::vector<double> inverse_diagonal(const pamg::CsrMatrix& a) {
  std::vector<double> inv(a.rows);
  for (index_t i = 0; i < a.rows; ++i)
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] == i) inv[i] = 1 / a.val[k];
  return inv;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

// rc = -(P^T U) x after a forward sweep from zero equals r = b - A x restricted by sums over the
// aggregates, to rounding: random matrices (symmetric and one-sided patterns), random aggregates,
// blocks of several sizes (one block; blocks that cut couplings), double and float values.
TEST(CycleKernels, RestrictedResidualMatchesResidualThenRestriction) {
  int cases = 0;
  for (unsigned seed = 1; seed <= 6; ++seed)
    for (bool symmetric : {true, false})
      for (int block_rows : {7, 64, 1 << 20}) {
        const pamg::CsrMatrix a = random_csr(900 + 37 * seed, seed, symmetric);
        const RandomAggregates g = random_aggregates(a.rows, seed + 100);
        const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), block_rows);
        const std::vector<double> inv = inverse_diagonal(a);
        const std::vector<double> b = random_vector(a.rows, seed + 200);
        const std::vector<float> val32(a.val.begin(), a.val.end());
        for (bool single : {false, true}) {
          std::vector<double> x(a.rows, 0.0), r(a.rows), rc_ref(g.count, 0.0), rc(g.count);
          if (single)
            pamg::gauss_seidel_forward(a.view(), val32, inv, b, x, sb);
          else
            pamg::gauss_seidel_forward(a.view(), inv, b, x, sb);
          for (index_t i = 0; i < a.rows; ++i) {  // the unfused residual, at the sweep's precision
            double s = b[i];
            for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
              s -= (single ? static_cast<double>(val32[k]) : a.val[k]) * x[a.col[k]];
            r[i] = s;
          }
          for (index_t c = 0; c < g.count; ++c)
            for (index_t m = g.members_ptr[c]; m < g.members_ptr[c + 1]; ++m)
              rc_ref[c] += r[g.members[m]];
          const pamg::RestrictedUpper ru = pamg::restricted_upper(
              a.view(), single ? std::span<const float>(val32) : std::span<const float>(), sb,
              g.members_ptr, g.members);
          EXPECT_EQ(ru.val32.empty(), !single);
          EXPECT_LT(ru.nnz(), a.nnz());  // only the later entries
          pamg::restrict_after_forward_sweep(ru, x, rc);
          // The two differ by the order of the sums and by s_i - a_ii x_i (zero in exact
          // arithmetic); with float values the diagonal's rounding a_ii - a32_ii is an entry of
          // the restricted part, so both agree to double rounding.
          const double tol = 1e-12 * max_abs(b);
          double worst = 0;
          for (index_t c = 0; c < g.count; ++c) worst = std::max(worst, std::abs(rc[c] - rc_ref[c]));
          EXPECT_LE(worst, tol) << "seed " << seed << " blocks " << block_rows
                                << (single ? " float" : " double");
          EXPECT_GT(max_abs(rc_ref), 0.01);  // not vacuous: the residual is not rounding noise
          ++cases;
        }
      }
  EXPECT_EQ(cases, 72);
}

// Built by coarse-row ranges per thread: the same arrays at 1 and 2 threads (above the
// parallel bound of 50 000 rows).
TEST(CycleKernels, RestrictedUpperDoesNotDependOnThreads) {
  const pamg::CsrMatrix a = random_csr(60000, 3, true);
  const RandomAggregates g = random_aggregates(a.rows, 4);
  const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), 4096);
  const int saved = omp_get_max_threads();
  std::vector<pamg::RestrictedUpper> built;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    built.push_back(pamg::restricted_upper(a.view(), {}, sb, g.members_ptr, g.members));
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(built[0].row_ptr, built[1].row_ptr);
  EXPECT_EQ(built[0].col, built[1].col);
  EXPECT_EQ(built[0].val, built[1].val);
}

// x += P (c1 v + c2 d) without the coarse vector: bitwise ec = c1 v + c2 d, then x += P ec.
TEST(CycleKernels, ProlongateAddIsFormThenAdd) {
  const index_t n = 70001;
  const RandomAggregates g = random_aggregates(n, 5);
  const std::vector<double> v = random_vector(g.count, 6), d = random_vector(g.count, 7),
                            x0 = random_vector(n, 8);
  for (int form = 0; form < 3; ++form) {
    const double c1 = form == 1 ? 1.0 : 0.37, c2 = form == 0 ? -1.9 : 0.0;
    std::vector<double> ec(g.count), ref = x0, x = x0;
    for (index_t c = 0; c < g.count; ++c) ec[c] = form == 0 ? c1 * v[c] + c2 * d[c] : c1 * v[c];
    for (index_t i = 0; i < n; ++i)
      if (g.aggregate[i] >= 0) ref[i] += ec[g.aggregate[i]];
    pamg::prolongate_add(g.aggregate, c1, v, c2, form == 0 ? std::span<const double>(d) : std::span<const double>(), x);
    EXPECT_EQ(x, ref) << "form " << form;
  }
}

// y = A x and the inner products after it in one pass: bitwise spmv then dots, with pairs that
// read y, in double and float values, over several chunks.
TEST(CycleKernels, SpmvDotsIsSpmvThenDots) {
  const pamg::CsrMatrix a = random_csr(3 * 4096 + 77, 9, false);
  const std::vector<float> val32(a.val.begin(), a.val.end());
  const std::vector<double> x = random_vector(a.rows, 10), r = random_vector(a.rows, 11);
  for (bool single : {false, true}) {
    std::vector<double> y(a.rows), yref(a.rows);
    for (index_t i = 0; i < a.rows; ++i) {
      double s = 0;
      for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
        s += (single ? static_cast<double>(val32[k]) : a.val[k]) * x[a.col[k]];
      yref[i] = s;
    }
    double ref[3], out[3];
    pamg::dots({{r, r}, {x, yref}, {yref, yref}}, ref);
    pamg::spmv_dots(a.view(), single ? std::span<const float>(val32) : std::span<const float>(),
                    x, y, {{r, r}, {x, y}, {y, y}}, out);
    EXPECT_EQ(y, yref);
    for (int p = 0; p < 3; ++p) EXPECT_EQ(out[p], ref[p]) << p;
  }
}

TEST(CycleKernels, XpayNorm2IsLoopThenNorm) {
  const std::vector<double> x = random_vector(50001, 12), y = random_vector(50001, 13);
  std::vector<double> z(x.size()), ref(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) ref[i] = x[i] - 0.3 * y[i];
  const double nref = pamg::dot(ref, ref);
  EXPECT_EQ(pamg::xpay_norm2(x, -0.3, y, z), nref);
  EXPECT_EQ(z, ref);
}

namespace {

struct CycleCase {
  const char* name;
  pamg::CsrMatrix a;
};

std::vector<CycleCase> cycle_cases() {
  std::vector<CycleCase> out;
  out.push_back({"poisson2d", pamg::gallery::poisson2d(128, 128)});
  out.push_back({"poisson3d", pamg::gallery::poisson3d(24, 24, 24)});
  out.push_back({"convection-diffusion", pamg::gallery::convection_diffusion2d(128, 128, 10)});
  out.push_back({"perturbed", pamg::gallery::perturbed_poisson2d(128, 128, 0.5, 11)});
  out.push_back({"anisotropic", pamg::gallery::poisson2d(128, 128, 0.01)});
  return out;
}

}  // namespace

// One application of the fused cycle against the unfused one, in double (to double rounding)
// and in single precision (to float rounding), on the standard test problems.
TEST(CycleKernels, FusedCycleMatchesTheUnfusedOne) {
  for (const CycleCase& c : cycle_cases())
    for (bool single : {false, true}) {
      pamg::HierarchyParams hp;
      hp.coarse_size = 100;
      hp.single_precision_cycle = single;
      pamg::Hierarchy h(c.a.view(), hp);
      ASSERT_GE(h.num_levels(), 3) << c.name;
      pamg::KCycle cycle(h, {});
      const std::vector<double> r = random_vector(c.a.rows, 21);
      std::vector<double> fused(c.a.rows), unfused(c.a.rows), diff(c.a.rows);
      cycle.apply(r, fused);
      cycle.set_fused(false);
      cycle.apply(r, unfused);
      for (std::size_t i = 0; i < diff.size(); ++i) diff[i] = fused[i] - unfused[i];
      EXPECT_LE(pamg::norm2(diff), (single ? 1e-5 : 1e-11) * pamg::norm2(unfused))
          << c.name << (single ? " single" : " double");
      EXPECT_GT(pamg::norm2(unfused), 0.0);
    }
}

// The solves take exactly the iterations of the unfused cycle (BiCGSTAB and FCG/GCR), and the
// fused cycle makes one pass less over the matrix of every level it smooths.
TEST(CycleKernels, SolveIterationsAreThoseOfTheUnfusedCycle) {
  for (const CycleCase& c : cycle_cases())
    for (pamg::KrylovMethod method : {pamg::KrylovMethod::bicgstab, pamg::KrylovMethod::fcg,
                                      pamg::KrylovMethod::gcr}) {
      const bool symmetric = std::string(c.name) != "convection-diffusion";
      if ((method == pamg::KrylovMethod::fcg && !symmetric) ||
          (method == pamg::KrylovMethod::gcr && symmetric))
        continue;
      pamg::HierarchyParams hp;
      hp.coarse_size = 100;
      pamg::Hierarchy h(c.a.view(), hp);
      pamg::KCycle cycle(h, {});
      int iterations[2];
      long long fine_passes[2];
      for (int fused = 0; fused < 2; ++fused) {
        cycle.set_fused(fused == 1);
        cycle.reset_counts();
        std::vector<double> b(c.a.rows, 1.0), x(c.a.rows, 0.0);
        pamg::KrylovParams kp;
        kp.method = method;
        pamg::SolveReport rep;
        pamg::krylov_solve(c.a.view(), cycle, b, x, kp, rep);
        EXPECT_TRUE(rep.converged) << c.name;
        iterations[fused] = rep.iterations;
        fine_passes[fused] = cycle.counts()[0].matrix_passes + cycle.counts()[0].first_sweep_passes;
        EXPECT_EQ(cycle.counts()[0].first_sweep_passes, fused ? cycle.counts()[0].visits : 0);
        EXPECT_EQ(cycle.counts()[0].restricted_passes, fused ? cycle.counts()[0].visits : 0);
      }
      EXPECT_EQ(iterations[1], iterations[0]) << c.name << " " << pamg::to_string(method);
      EXPECT_EQ(fine_passes[1] * 3, fine_passes[0] * 2) << c.name;  // 3 passes -> 2 per visit
    }
}

// The fused cycle, like the unfused one, gives bitwise the same result at 1 and 2 threads
// (above the parallel bound).
TEST(CycleKernels, FusedCycleDoesNotDependOnThreads) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(300, 300, 0.5, 3);
  pamg::Hierarchy h(a.view(), {});
  const std::vector<double> r = random_vector(a.rows, 22);
  const int saved = omp_get_max_threads();
  std::vector<std::vector<double>> z;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    pamg::KCycle cycle(h, {});
    z.emplace_back(a.rows);
    cycle.apply(r, z.back());
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(z[0], z[1]);
}

// The pure Neumann Laplacian (singular, constants in the kernel) with a right-hand side in the
// range: the coarsest solve works in the complement of the constants, so the solve converges
// whatever the rounding of the restricted residual. Before, its factorisation turned the
// rounding-level constant part of the coarse right-hand side into arbitrary constants, and the
// double-precision cycle (fused or not) and the fused single-precision one ended `not_finite`
// after 450-490 iterations while the unfused single-precision one converged in 9.
TEST(CycleKernels, NeumannConvergesOnEveryPath) {
  const pamg::CsrMatrix a = pamg::testing::neumann_laplacian(100);
  std::vector<double> xs(a.rows), b(a.rows);
  for (index_t i = 0; i < a.rows; ++i) xs[i] = std::sin(0.1 * i) + 0.01 * i;
  pamg::spmv(a.view(), xs, b);
  for (bool single : {true, false}) {
    pamg::HierarchyParams hp;
    hp.single_precision_cycle = single;
    pamg::Hierarchy h(a.view(), hp);
    ASSERT_GE(h.num_levels(), 2);
    pamg::KCycle cycle(h, {});
    for (bool fused : {false, true}) {
      cycle.set_fused(fused);
      std::vector<double> x(a.rows, 0.0);
      pamg::SolveReport rep;
      pamg::krylov_solve(a.view(), cycle, b, x, {}, rep);
      EXPECT_TRUE(rep.converged) << (single ? "single" : "double") << (fused ? " fused" : "");
      EXPECT_LE(rep.iterations, 10);
    }
  }
}
