// The Galerkin product P^T A P of piecewise-constant prolongation: the same matrix, bit for bit,
// whatever the thread count (galerkin hands out chunks of coarse rows to whichever thread is
// free, so the split differs from run to run), and equal to a plain reference.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/csr.hpp"

namespace {

// A non-symmetric random matrix of n rows, about 1 + extra entries a row, columns anywhere.
pamg::CsrMatrix scattered_matrix(pamg::index_t n, std::uint64_t seed, int extra = 5) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<pamg::index_t> pick(0, n - 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<pamg::index_t> ri, ci;
  std::vector<double> v;
  for (pamg::index_t i = 0; i < n; ++i) {
    ri.push_back(i), ci.push_back(i), v.push_back(4.0 + u(rng));
    for (int e = 0; e < extra; ++e) ri.push_back(i), ci.push_back(pick(rng)), v.push_back(u(rng));
  }
  return pamg::from_triplets(n, n, ri, ci, v, pamg::Duplicates::sum);
}

// Fine rows dealt to nc aggregates at random (so an aggregate's rows are spread over the
// matrix), one in 20 left out (-1), every aggregate non-empty.
pamg::Aggregates scattered_aggregates(pamg::index_t n, pamg::index_t nc, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<pamg::index_t> pick(0, nc - 1);
  pamg::Aggregates agg;
  agg.count = nc;
  agg.aggregate.resize(n);
  for (pamg::index_t i = 0; i < n; ++i)
    agg.aggregate[i] = i < nc ? i : (rng() % 20 == 0 ? -1 : pick(rng));
  std::shuffle(agg.aggregate.begin(), agg.aggregate.end(), rng);
  return agg;
}

// P^T A P row by row with ordered maps, summing in the same order as galerkin (fine rows of an
// aggregate in increasing order, each row's entries in order), so equal to the last bit.
pamg::CsrMatrix reference(const pamg::CsrMatrix& a, const pamg::Aggregates& agg) {
  std::vector<std::map<pamg::index_t, double>> rows(agg.count);
  for (pamg::index_t i = 0; i < a.rows; ++i) {
    const pamg::index_t ic = agg.aggregate[i];
    if (ic < 0) continue;
    for (pamg::offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const pamg::index_t jc = agg.aggregate[a.col[k]];
      if (jc < 0) continue;
      auto [it, fresh] = rows[ic].try_emplace(jc, a.val[k]);
      if (!fresh) it->second += a.val[k];
    }
  }
  pamg::CsrMatrix c;
  c.rows = c.cols = agg.count;
  for (const auto& row : rows) {
    for (const auto& [j, x] : row) c.col.push_back(j), c.val.push_back(x);
    c.row_ptr.push_back(static_cast<pamg::offset_t>(c.col.size()));
  }
  return c;
}

TEST(Galerkin, SameMatrixAtOneTwoAndThreeThreads) {
  // 60 000 coarse rows: above the parallel threshold (detail::kParallelRows). About 6 entries a
  // row and about 11: the rows are built with a branch below 10 entries a row, with the dense
  // accumulator from 10 on (galerkin_rows.hpp, use_dense), and both must give the reference bit
  // for bit.
  for (const auto& [n, extra] : {std::pair<pamg::index_t, int>{240000, 5}, {100000, 10}}) {
    SCOPED_TRACE(extra);
    const pamg::index_t nc = 60000;
    const pamg::CsrMatrix a = scattered_matrix(n, 3, extra);
    const pamg::Aggregates agg = scattered_aggregates(n, nc, 4);
    const pamg::CsrMatrix ref = reference(a, agg);
    const int saved = omp_get_max_threads();
    for (int threads : {1, 2, 3}) {
      SCOPED_TRACE(threads);
      omp_set_num_threads(threads);
      for (int repeat = 0; repeat < 2; ++repeat) {  // the second call reuses the marker arrays
        const pamg::CsrMatrix c = pamg::galerkin(a.view(), agg);
        ASSERT_EQ(c.rows, nc);
        ASSERT_EQ(c.cols, nc);
        EXPECT_EQ(c.row_ptr, ref.row_ptr);
        EXPECT_EQ(c.col, ref.col);
        EXPECT_EQ(c.val, ref.val);
      }
    }
    omp_set_num_threads(saved);
  }
}

TEST(Galerkin, SmallerCallAfterALargerOneAtTwoThreads) {
  // The per-thread marker arrays keep the larger call's size: a smaller product after it must
  // not see its stale entries.
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  const pamg::CsrMatrix big = scattered_matrix(240000, 5);
  (void)pamg::galerkin(big.view(), scattered_aggregates(240000, 90000, 6));
  const pamg::CsrMatrix a = scattered_matrix(200000, 7);
  const pamg::Aggregates agg = scattered_aggregates(200000, 55000, 8);
  const pamg::CsrMatrix c = pamg::galerkin(a.view(), agg);
  omp_set_num_threads(saved);
  const pamg::CsrMatrix ref = reference(a, agg);
  EXPECT_EQ(c.row_ptr, ref.row_ptr);
  EXPECT_EQ(c.col, ref.col);
  EXPECT_EQ(c.val, ref.val);
}

TEST(Galerkin, EverySortOfACoarseRowAtOneAndTwoThreads) {
  // Particle-like rows (13 entries, galerkin_rows.hpp's dense accumulator and rank sort) in
  // aggregates of 1, 2 and 3 rows, so that coarse rows of up to 16 entries, of 17-32 and of more
  // than 32 come out (the 4-vector and 8-vector rank sorts and the insertion sort): all equal to
  // the reference.
  const pamg::index_t n = 120000;
  const pamg::CsrMatrix a = scattered_matrix(n, 11, 12);
  pamg::Aggregates agg;
  agg.aggregate.assign(n, -1);
  for (pamg::index_t i = 0, size = 1; i < n; i += size, size = size % 3 + 1) {
    for (pamg::index_t k = i; k < std::min(n, i + size); ++k) agg.aggregate[k] = agg.count;
    ++agg.count;
  }
  const pamg::CsrMatrix ref = reference(a, agg);
  int lengths[3] = {0, 0, 0};  // rows of <= 16, 17-32, > 32 entries
  for (pamg::index_t ic = 0; ic < agg.count; ++ic) {
    const auto len = ref.row_ptr[ic + 1] - ref.row_ptr[ic];
    ++lengths[len <= 16 ? 0 : len <= 32 ? 1 : 2];
  }
  EXPECT_GT(lengths[0], 1000);
  EXPECT_GT(lengths[1], 1000);
  EXPECT_GT(lengths[2], 1000);
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    omp_set_num_threads(threads);
    const pamg::CsrMatrix c = pamg::galerkin(a.view(), agg);
    EXPECT_EQ(c.row_ptr, ref.row_ptr);
    EXPECT_EQ(c.col, ref.col);
    EXPECT_EQ(c.val, ref.val);
  }
  omp_set_num_threads(saved);
}


TEST(Galerkin, LargeOutputTheSameAtOneTwoAndFourThreads) {
  // Output arrays of many huge pages (about 3M coarse entries, 36 MB), aggregates of scattered
  // rows and three very large ones (members from every thread's share of the rows): at 2 and 4
  // threads every call (the split of chunks differs from call to call) must give the 1-thread
  // matrix bit for bit, whatever the product does in parallel (grouping the members, copying
  // the back threads' rows into place; log, "Session 12: the Galerkin product at 2 threads").
  const pamg::index_t n = 300000, nc = 150000;
  const pamg::CsrMatrix a = scattered_matrix(n, 21, 12);
  pamg::Aggregates agg = scattered_aggregates(n, nc, 22);
  for (pamg::index_t i = 0; i < n; i += 97) agg.aggregate[i] = i % 3;  // three big aggregates
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const pamg::CsrMatrix one = pamg::galerkin(a.view(), agg);
  ASSERT_GT(one.nnz(), 2500000);
  for (int threads : {2, 4}) {
    SCOPED_TRACE(threads);
    omp_set_num_threads(threads);
    for (int repeat = 0; repeat < 3; ++repeat) {
      const pamg::CsrMatrix c = pamg::galerkin(a.view(), agg);
      EXPECT_EQ(c.row_ptr, one.row_ptr);
      EXPECT_EQ(c.col, one.col);
      EXPECT_EQ(c.val, one.val);
    }
  }
  omp_set_num_threads(saved);
}

}  // namespace
