// restricted_upper() entry for entry against a reference written from its definition: per
// aggregate, its members' rows in member order, each row's entries in storage order, kept when
// the column is relaxed after the row (then -a_ij) and at the diagonal when its float rounding
// is not zero (then a_ii - a32_ii). Its row ranges against first_sweep_ranges(). The matrices
// mix the rows the builder copies as one run (sorted, inside the row's block, one diagonal) with
// rows it must test entry by entry: unsorted rows, rows reaching other blocks, exact diagonals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "pamg/cycle_kernels.hpp"
#include "pamg/kcycle.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

using pamg::index_t;
using pamg::offset_t;

// Banded random rows (columns within 9 of the row, some far unless not far_columns), a dominant
// diagonal that is a float exactly in every fifth row, and every seventh row stored unsorted.
pamg::CsrMatrix mixed_csr(index_t n, unsigned seed, bool far_columns = true) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> near(-9, 9), count(0, 7);
  std::uniform_int_distribution<index_t> far(0, n - 1);
  std::uniform_real_distribution<double> val(-1.0, 0.2);
  pamg::CsrMatrix a;
  a.rows = a.cols = n;
  for (index_t i = 0; i < n; ++i) {
    std::vector<std::pair<index_t, double>> row;
    const int m = count(rng);
    for (int e = 0; e < m; ++e) {
      const bool to_far = rng() % 6 == 0 && far_columns;
      const index_t j = to_far ? far(rng) : std::clamp<index_t>(i + near(rng), 0, n - 1);
      if (j == i || std::any_of(row.begin(), row.end(), [&](auto& p) { return p.first == j; }))
        continue;
      row.push_back({j, val(rng)});
    }
    row.push_back({i, i % 5 == 0 ? 8.0 : 8.0 + 0.01 * (i % 7) + 1e-9});
    std::sort(row.begin(), row.end());
    if (i % 7 == 3) std::reverse(row.begin(), row.end());
    for (auto& [j, v] : row) {
      a.col.push_back(j);
      a.val.push_back(v);
    }
    a.row_ptr.push_back(static_cast<offset_t>(a.col.size()));
  }
  return a;
}

// Aggregates of 1-3 consecutive rows, every ninth row in none; members ascending.
void consecutive_aggregates(index_t n, unsigned seed, std::vector<index_t>& members_ptr,
                            std::vector<index_t>& members) {
  members_ptr.assign(1, 0);
  members.clear();
  for (index_t i = 0; i < n;) {
    const index_t size = std::min<index_t>(1 + (i * 7 + seed) % 3, n - i);
    for (index_t m = i; m < i + size; ++m)
      if (m % 9 != 4) members.push_back(m);
    if (static_cast<index_t>(members.size()) > members_ptr.back())
      members_ptr.push_back(static_cast<index_t>(members.size()));
    i += size;
  }
}

}  // namespace

TEST(RestrictedUpper, EveryEntryIsTheDefinitions) {
  int cases = 0, plain_rows = 0, other_rows = 0;
  struct Case {
    unsigned seed;
    index_t n;
    int block_rows;
  };
  std::vector<Case> all;
  for (unsigned seed = 1; seed <= 3; ++seed)
    for (int block_rows : {5, 64, 1 << 20})
      all.push_back({seed, 700 + 51 * static_cast<index_t>(seed), block_rows});
  // Levels above the parallel bound (50000 rows), blocks of a size that is no power of two and
  // of the default (the block numbers are found by multiplication, sweep_order.hpp).
  all.push_back({4, 60000, 3000});
  all.push_back({5, 60001, 16384});
  for (const auto& [seed, n, block_rows] : all) {
    {
      const pamg::CsrMatrix a = mixed_csr(n, seed);
      std::vector<index_t> members_ptr, members;
      consecutive_aggregates(a.rows, seed, members_ptr, members);
      const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), block_rows);
      std::vector<index_t> rank(sb.blocks.size());
      for (std::size_t q = 0; q < sb.blocks.size(); ++q) rank[sb.blocks[q]] = static_cast<index_t>(q);
      auto later = [&](index_t i, index_t j) {
        return i / block_rows == j / block_rows ? j > i : rank[j / block_rows] > rank[i / block_rows];
      };
      const std::vector<float> val32(a.val.begin(), a.val.end());
      for (bool single : {false, true}) {
        std::vector<offset_t> ref_ptr{0};
        std::vector<index_t> ref_col;
        std::vector<double> ref_val;
        for (std::size_t c = 0; c + 1 < members_ptr.size(); ++c) {
          for (index_t m = members_ptr[c]; m < members_ptr[c + 1]; ++m) {
            const index_t i = members[m];
            bool sorted = true, inside = true;
            for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
              const index_t j = a.col[k];
              if (k > a.row_ptr[i]) sorted &= j > a.col[k - 1];
              inside &= j / block_rows == i / block_rows;
              if (j == i) {
                const double d = a.val[k] - static_cast<double>(val32[k]);
                if (single && d != 0) {
                  ref_col.push_back(i);
                  ref_val.push_back(static_cast<float>(d));
                }
              } else if (later(i, j)) {
                ref_col.push_back(j);
                ref_val.push_back(single ? -static_cast<double>(val32[k]) : -a.val[k]);
              }
            }
            (sorted && inside ? plain_rows : other_rows) += 1;
          }
          ref_ptr.push_back(static_cast<offset_t>(ref_col.size()));
        }
        pamg::detail::HugeVector<std::uint32_t> ranges(2 * static_cast<std::size_t>(a.rows));
        const pamg::RestrictedUpper ru = pamg::restricted_upper(
            a.view(), single ? std::span<const float>(val32) : std::span<const float>(), sb,
            members_ptr, members, ranges);
        ASSERT_EQ(std::vector<offset_t>(ru.row_ptr.begin(), ru.row_ptr.end()), ref_ptr);
        EXPECT_EQ(std::vector<index_t>(ru.col.begin(), ru.col.end()), ref_col);
        std::vector<double> got(ru.nnz());
        for (offset_t e = 0; e < ru.nnz(); ++e) got[e] = single ? ru.val32[e] : ru.val[e];
        EXPECT_EQ(got, ref_val) << "seed " << seed << " blocks " << block_rows;
        // Without the ranges (the plain rows' places then in arrays of their own): the same.
        const pamg::RestrictedUpper alone = pamg::restricted_upper(
            a.view(), single ? std::span<const float>(val32) : std::span<const float>(), sb,
            members_ptr, members);
        EXPECT_TRUE(alone.row_ptr == ru.row_ptr && alone.col == ru.col && alone.val == ru.val &&
                    alone.val32 == ru.val32);
        EXPECT_EQ(ranges, pamg::first_sweep_ranges(a.view(), sb));
        // The ranges from their definition: first to last entry relaxed before the row.
        pamg::detail::HugeVector<std::uint32_t> ref_ranges(2 * static_cast<std::size_t>(a.rows));
        for (index_t i = 0; i < a.rows; ++i) {
          offset_t first = -1, last = a.row_ptr[i];
          for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
            if (a.col[k] != i && !later(i, a.col[k])) {
              if (first < 0) first = k;
              last = k + 1;
            }
          ref_ranges[2 * i] = static_cast<std::uint32_t>(first < 0 ? 0 : first - a.row_ptr[i]);
          ref_ranges[2 * i + 1] = static_cast<std::uint32_t>(last - a.row_ptr[i]);
        }
        EXPECT_EQ(ranges, ref_ranges) << "seed " << seed << " blocks " << block_rows;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 22);
  // Not vacuous: both kinds of row occur often.
  EXPECT_GT(plain_rows, 1000);
  EXPECT_GT(other_rows, 1000);
}

// The K-cycle's compact columns (2 bytes an entry from the aggregate's first member) are the
// full columns entry for entry, with the same row pointers, values and first-sweep ranges, and
// the restricted residual from them is bitwise the full one's, at 1 and 2 threads. Where a
// column or a member lies too far (far couplings at 60000 rows; aggregates pairing rows 20000
// apart), the builder keeps the full columns.
TEST(RestrictedUpper, CompactColumnsAreTheFullOnesAndRestrictBitwise) {
  struct Case {
    index_t n;
    bool far_columns, far_members;
    int block_rows;
    bool compact;  // expected
  };
  const Case all[] = {{800, true, false, 64, true},       {60001, false, false, 16384, true},
                      {60001, false, false, 3000, true},  {60000, true, false, 16384, false},
                      {40000, false, true, 16384, false}};
  int compacted = 0;
  const int saved = omp_get_max_threads();
  for (const Case& t : all) {
    const pamg::CsrMatrix a = mixed_csr(t.n, 11, t.far_columns);
    std::vector<index_t> members_ptr, members;
    if (t.far_members) {  // {i, i + n/2}
      members_ptr.assign(1, 0);
      for (index_t i = 0; i < t.n / 2; ++i) {
        members.insert(members.end(), {i, i + t.n / 2});
        members_ptr.push_back(static_cast<index_t>(members.size()));
      }
    } else {
      consecutive_aggregates(a.rows, 11, members_ptr, members);
    }
    const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), t.block_rows);
    const std::vector<float> val32(a.val.begin(), a.val.end());
    std::vector<double> x(static_cast<std::size_t>(a.rows));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (double& v : x) v = u(rng);
    for (bool single : {false, true}) {
      const std::span<const float> v32 = single ? std::span<const float>(val32) : std::span<const float>();
      const auto nr = 2 * static_cast<std::size_t>(a.rows);
      pamg::detail::HugeVector<std::uint32_t> ranges(nr), ranges_c(nr);
      const pamg::RestrictedUpper full =
          pamg::restricted_upper(a.view(), v32, sb, members_ptr, members, ranges);
      for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        const pamg::RestrictedUpper c =
            pamg::restricted_upper(a.view(), v32, sb, members_ptr, members, ranges_c, true);
        ASSERT_EQ(c.col16.empty(), !t.compact) << t.n << " rows, " << threads << " threads";
        EXPECT_EQ(c.col.empty(), t.compact);
        EXPECT_TRUE(c.row_ptr == full.row_ptr && c.val == full.val && c.val32 == full.val32);
        EXPECT_EQ(ranges_c, ranges);
        std::vector<index_t> cols;
        for (index_t r = 0; r < c.rows; ++r)
          for (offset_t e = c.row_ptr[r]; e < c.row_ptr[r + 1]; ++e) cols.push_back(c.column(e, r));
        EXPECT_EQ(cols, std::vector<index_t>(full.col.begin(), full.col.end()));
        std::vector<double> rc_full(static_cast<std::size_t>(c.rows)), rc(rc_full.size());
        pamg::restrict_after_forward_sweep(full, x, rc_full);
        pamg::restrict_after_forward_sweep(c, x, rc);
        EXPECT_EQ(rc, rc_full) << t.n << " rows, " << threads << " threads";  // bitwise
        // 2 bytes an entry less, 4 more an aggregate (its base); the same when not compact.
        const double saved = t.compact ? 2.0 * c.nnz() - 4.0 * c.rows : 0.0;
        EXPECT_EQ(c.bytes(), full.bytes() - saved);
        compacted += c.col16.empty() ? 0 : 1;
      }
      omp_set_num_threads(saved);
    }
  }
  EXPECT_EQ(compacted, 12);
}
