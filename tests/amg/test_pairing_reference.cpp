// The pairing (aggregation_pairing.cpp) against a literal, slow statement of its rule: the
// bucket lists are stacks with lazy deletion and the partner search uses selects, for speed,
// and they must choose exactly what the rule says, ties included.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/gallery.hpp"

namespace {

using pamg::index_t;
using pamg::offset_t;

// One block [lo, hi) of the rule, O(n^2): strong set S_i = {j != i, not left out, a_ij <=
// beta min_k a_ik < 0}; m_i = #{j unmarked in the block: i in S_j} + #{j >= hi: j in S_i}; take
// the unmarked row of smallest m_i, among equals the one whose m_i was set last (all rows set
// first in reverse order, so row lo is the last), pair it with its unmarked in-block strong
// neighbour of most negative a_ij (the first in column order among equals); a marked row lowers
// m_j (down to 0) of every unmarked j in its in-block strong set, in column order. Aggregates
// numbered per block in the order of their first row, blocks one after the other.
void reference_block(const pamg::CsrView& a, double beta, const std::vector<char>& out, index_t lo,
                     index_t hi, index_t& next, std::vector<index_t>& agg) {
  const index_t nb = hi - lo;
  std::vector<std::vector<index_t>> strong(nb);
  std::vector<long long> m(nb, 0), stamp(nb, 0);
  for (index_t il = 0; il < nb; ++il) {
    const index_t i = lo + il;
    if (out[i]) continue;
    double most = 0;
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] != i) most = std::min(most, a.val[k]);
    if (most >= 0) continue;
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const index_t j = a.col[k];
      if (j == i || out[j] || a.val[k] > beta * most) continue;
      if (j >= lo && j < hi) strong[il].push_back(j - lo);
      if (j >= hi) ++m[il];
    }
  }
  for (index_t il = 0; il < nb; ++il)
    for (index_t jl : strong[il]) ++m[jl];
  std::vector<char> marked(nb);
  long long clock = 0;
  for (index_t il = nb - 1; il >= 0; --il) {
    marked[il] = out[lo + il];
    stamp[il] = clock++;
  }
  std::vector<index_t> local(nb, -1);
  index_t count = 0;
  auto mark = [&](index_t il) {
    marked[il] = 1;
    for (index_t jl : strong[il])
      if (!marked[jl] && m[jl] > 0) --m[jl], stamp[jl] = clock++;
  };
  for (;;) {
    index_t pick = -1;
    for (index_t il = 0; il < nb; ++il)
      if (!marked[il] &&
          (pick < 0 || m[il] < m[pick] || (m[il] == m[pick] && stamp[il] > stamp[pick])))
        pick = il;
    if (pick < 0) break;
    index_t partner = -1;
    double best = 0;
    const index_t i = lo + pick;
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const index_t jl = a.col[k] - lo;
      const bool in_s =
          std::find(strong[pick].begin(), strong[pick].end(), jl) != strong[pick].end();
      if (in_s && !marked[jl] && a.val[k] < best) best = a.val[k], partner = jl;
    }
    local[pick] = count;
    mark(pick);
    if (partner >= 0) local[partner] = count, mark(partner);
    ++count;
  }
  std::vector<index_t> relabel(count, -1);
  for (index_t il = 0; il < nb; ++il) {
    if (local[il] < 0) continue;
    if (relabel[local[il]] < 0) relabel[local[il]] = next++;
    agg[lo + il] = relabel[local[il]];
  }
}

std::vector<index_t> reference_pairing(const pamg::CsrView& a, const pamg::AggregationParams& p) {
  std::vector<char> out(a.rows, 0);
  for (index_t i = 0; i < a.rows; ++i) {
    double diag = 0, off = 0;
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      (a.col[k] == i ? diag : off) += a.col[k] == i ? a.val[k] : std::abs(a.val[k]);
    out[i] = diag >= p.diagonal_dominance * off;
  }
  const std::vector<index_t> starts = pamg::pairing_block_starts(a, p.block_rows);
  std::vector<index_t> agg(a.rows, -1);
  index_t next = 0;
  for (std::size_t b = 0; b + 1 < starts.size(); ++b)
    reference_block(a, p.strength, out, starts[b], starts[b + 1], next, agg);
  return agg;
}

// A symmetric matrix with many equal couplings (ties in both the counts and the partner
// search) and some dominant rows left out.
pamg::CsrMatrix tied_matrix(index_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<index_t> pick(0, n - 1);
  std::uniform_int_distribution<int> level(1, 3);
  std::vector<index_t> ri, ci;
  std::vector<double> v, sum(n, 0.0);
  for (index_t i = 0; i < n; ++i)
    for (int e = 0; e < 3; ++e) {
      const index_t j = (e == 0) ? (i + 1) % n : pick(rng);
      if (j == i) continue;
      const double w = -0.5 * level(rng);  // three values only: many ties
      ri.insert(ri.end(), {i, j});
      ci.insert(ci.end(), {j, i});
      v.insert(v.end(), {w, w});
      sum[i] -= w;
      sum[j] -= w;
    }
  for (index_t i = 0; i < n; ++i) {
    ri.push_back(i), ci.push_back(i);
    v.push_back(i % 97 == 5 ? 100 * sum[i] : sum[i] + 0.01);  // every 97th row left out
  }
  return pamg::from_triplets(n, n, ri, ci, v, pamg::Duplicates::sum);
}

}  // namespace

TEST(PairingReference, MatchesTheRuleWithTiesAndLeftOutRows) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const pamg::CsrMatrix a = tied_matrix(1500, seed);
    for (int block_rows : {0, 400}) {
      pamg::AggregationParams p;
      p.block_rows = block_rows;
      const pamg::Aggregates got = pamg::pairwise_aggregation(a.view(), p, true, true);
      EXPECT_EQ(got.aggregate, reference_pairing(a.view(), p))
          << "seed " << seed << ", block_rows " << block_rows;
    }
  }
}

TEST(PairingReference, MatchesTheRuleOnAPerturbedGrid) {
  // Distinct weights, the MPS-like case; blocks cut between grid lines.
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(45, 40, 0.4, 11);
  for (int block_rows : {0, 500}) {
    pamg::AggregationParams p;
    p.block_rows = block_rows;
    const pamg::Aggregates got = pamg::pairwise_aggregation(a.view(), p, true, true);
    EXPECT_EQ(got.aggregate, reference_pairing(a.view(), p)) << "block_rows " << block_rows;
  }
}
