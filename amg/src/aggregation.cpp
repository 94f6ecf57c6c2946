#include "pamg/aggregation.hpp"

#include <algorithm>
#include <cmath>

#include "pamg/error.hpp"
#include "block_numbering.hpp"
#include "large_arrays.hpp"
#include "parallel.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pamg {

// Pairs are chosen on (A + A^T)/2 so that a non-symmetric matrix (upwind convection, LSMPS)
// aggregates along its couplings in both directions.
CsrMatrix symmetric_part(const CsrView& a) {
  const CsrMatrix t = transpose(a);
  CsrMatrix s;
  s.rows = s.cols = a.rows;
  s.row_ptr.assign(static_cast<std::size_t>(a.rows) + 1, 0);
  // Merge row i of A and of A^T (both sorted); called once to count and once to fill.
  auto merge_row = [&](index_t i, index_t* col, double* val) {
    offset_t p = a.row_ptr[i], pe = a.row_ptr[i + 1];
    offset_t q = t.row_ptr[i], qe = t.row_ptr[i + 1];
    index_t count = 0;
    while (p < pe || q < qe) {
      index_t j;
      double v = 0;
      if (q >= qe || (p < pe && a.col[p] < t.col[q])) {
        j = a.col[p];
        v = 0.5 * a.val[p++];
      } else if (p >= pe || t.col[q] < a.col[p]) {
        j = t.col[q];
        v = 0.5 * t.val[q++];
      } else {
        j = a.col[p];
        v = 0.5 * (a.val[p++] + t.val[q++]);
      }
      if (col) {
        col[count] = j;
        val[count] = v;
      }
      ++count;
    }
    return count;
  };
#pragma omp parallel for schedule(static) if (a.rows > detail::kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) s.row_ptr[i + 1] = merge_row(i, nullptr, nullptr);
  for (index_t i = 0; i < a.rows; ++i) s.row_ptr[i + 1] += s.row_ptr[i];
  s.col.resize(s.row_ptr.back());
  s.val.resize(s.row_ptr.back());
#pragma omp parallel for schedule(static) if (a.rows > detail::kParallelRows)
  for (index_t i = 0; i < a.rows; ++i)
    merge_row(i, s.col.data() + s.row_ptr[i], s.val.data() + s.row_ptr[i]);
  return s;
}

namespace {

// Doubly linked buckets of unmarked rows keyed by their count m_i of unmarked rows that
// strongly depend on them. Counts only decrease, so the minimum is found by a scan that moves
// down with the decrements and up past empty buckets: O(n + nnz) in all.
class Buckets {
 public:
  Buckets(index_t n, index_t max_key)
      : head_(static_cast<std::size_t>(max_key) + 1, -1),
        next_(detail::large_vector<index_t>(n, -1)),
        prev_(detail::large_vector<index_t>(n, -1)),
        key_(detail::large_vector<index_t>(n, -1)) {}
  void insert(index_t i, index_t key) {
    key_[i] = key;
    prev_[i] = -1;
    next_[i] = head_[key];
    if (head_[key] >= 0) prev_[head_[key]] = i;
    head_[key] = i;
    min_ = std::min(min_, key);
  }
  void remove(index_t i) {
    const index_t key = key_[i];
    if (key < 0) return;
    if (prev_[i] >= 0) next_[prev_[i]] = next_[i];
    else head_[key] = next_[i];
    if (next_[i] >= 0) prev_[next_[i]] = prev_[i];
    key_[i] = -1;
  }
  void decrement(index_t i) {
    const index_t key = key_[i];
    if (key <= 0) return;
    remove(i);
    insert(i, key - 1);
  }
  // The unmarked row with the smallest count, or -1 when none is left.
  index_t pop_min() {
    while (min_ < static_cast<index_t>(head_.size()) && head_[min_] < 0) ++min_;
    if (min_ >= static_cast<index_t>(head_.size())) return -1;
    const index_t i = head_[min_];
    remove(i);
    return i;
  }

 private:
  std::vector<index_t> head_, next_, prev_, key_;
  index_t min_ = 0;
};

}  // namespace

namespace {

// The pairing of one block of rows [lo, hi): strong couplings leave the block nowhere (the mask
// holds only in-block entries), so blocks pair independently. Writes block-local aggregate
// numbers, in the order of their first row, and returns their count.
// strong[k]: kInBlock when entry k is a strong coupling inside the block of its row, kAcross
// when it is strong but crosses into another block (it never pairs).
constexpr char kAcross = 1, kInBlock = 2;

index_t pair_block(const CsrView& s, const std::vector<char>& strong, std::vector<char>& marked,
                   const std::vector<index_t>& m, index_t lo, index_t hi,
                   std::vector<index_t>& aggregate) {
  const index_t nb = hi - lo;
  index_t max_m = 0;
  for (index_t i = lo; i < hi; ++i) max_m = std::max(max_m, m[i]);
  Buckets buckets(nb, max_m);
  // Inserted in reverse so that, among equal counts, rows come out in their natural order.
  for (index_t i = nb - 1; i >= 0; --i)
    if (!marked[lo + i]) buckets.insert(i, m[lo + i]);

  // A row leaving U lowers the count of every row in its strong set.
  auto mark = [&](index_t i) {
    marked[i] = 1;
    buckets.remove(i - lo);
    for (offset_t k = s.row_ptr[i]; k < s.row_ptr[i + 1]; ++k)
      if (strong[k] == kInBlock && !marked[s.col[k]]) buckets.decrement(s.col[k] - lo);
  };

  index_t count = 0;
  for (index_t il = buckets.pop_min(); il >= 0; il = buckets.pop_min()) {
    const index_t i = lo + il;
    // Partner: the unmarked strong neighbour with the most negative coupling (the first in
    // column order among equals).
    index_t partner = -1;
    double best = 0;
    for (offset_t k = s.row_ptr[i]; k < s.row_ptr[i + 1]; ++k)
      if (strong[k] == kInBlock && !marked[s.col[k]] && s.val[k] < best) {
        best = s.val[k];
        partner = s.col[k];
      }
    aggregate[i] = count;
    mark(i);
    if (partner >= 0) {
      aggregate[partner] = count;
      mark(partner);
    }
    ++count;
  }
  // Number the aggregates in the order of their first row, so that the coarse matrix keeps the
  // locality of the fine ordering (the order of the pairing loop jumps around the matrix).
  std::vector<index_t> relabel(count, -1);
  index_t next = 0;
  for (index_t i = lo; i < hi; ++i) {
    index_t& c = aggregate[i];
    if (c < 0) continue;
    if (relabel[c] < 0) relabel[c] = next++;
    c = relabel[c];
  }
  return count;
}

}  // namespace

Aggregates pairwise_aggregation(const CsrView& a, const AggregationParams& p,
                                bool exclude_dominant, bool symmetric) {
  const index_t n = a.rows;
  if (p.block_rows < 0) throw Error("aggregation: block_rows must be >= 0");
  CsrMatrix sym_storage;
  if (!symmetric) sym_storage = symmetric_part(a);
  const CsrView s = symmetric ? a : sym_storage.view();

  Aggregates out;
  detail::assign_large(out.aggregate, n, index_t{-1});
  std::vector<char> marked = detail::large_vector<char>(n, 0);

  // Rows left out: strongly diagonally dominant (a_ii >= delta sum_j |a_ij|), which includes
  // rows without off-diagonal entries (Dirichlet rows kept in the system).
  if (exclude_dominant) {
#pragma omp parallel for schedule(static) if (n > detail::kParallelRows)
    for (index_t i = 0; i < n; ++i) {
      double diag = 0, off = 0;
      for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
        (a.col[k] == i ? diag : off) += a.col[k] == i ? a.val[k] : std::abs(a.val[k]);
      if (diag >= p.diagonal_dominance * off) marked[i] = 1;
    }
  }

  // Blocks of rows, set by the parameter and the matrix and never by the thread count, pair
  // independently and in parallel: the aggregates are the same at any number of threads.
  const std::vector<index_t> starts = pairing_block_starts(s, p.block_rows);
  const auto nblocks = static_cast<index_t>(starts.size()) - 1;
  auto block_of = [&](index_t i) {
    return static_cast<index_t>(std::upper_bound(starts.begin(), starts.end(), i) - starts.begin()) - 1;
  };

  // Strong set S_i: j with -s_ij >= beta max_k(-s_ik), s the symmetrised matrix, j in the block
  // of i. Stored as a mask over the entries of s.
  std::vector<char> strong = detail::large_vector<char>(s.col.size(), 0);
  std::vector<index_t> m = detail::large_vector<index_t>(n, 0);
#pragma omp parallel for schedule(static) if (n > detail::kParallelRows)
  for (index_t i = 0; i < n; ++i) {
    double most_negative = 0;
    for (offset_t k = s.row_ptr[i]; k < s.row_ptr[i + 1]; ++k)
      if (s.col[k] != i) most_negative = std::min(most_negative, s.val[k]);
    if (most_negative >= 0) continue;
    const double threshold = p.strength * most_negative;
    const index_t b = nblocks > 1 ? block_of(i) : 0;
    const index_t blo = starts[b], bhi = starts[b + 1];
    index_t later = 0;
    for (offset_t k = s.row_ptr[i]; k < s.row_ptr[i + 1]; ++k) {
      const index_t j = s.col[k];
      if (j != i && s.val[k] <= threshold && !marked[j]) {
        strong[k] = j >= blo && j < bhi ? kInBlock : kAcross;
        later += j >= bhi;
      }
    }
    if (!marked[i]) m[i] = later;
  }
  // m_i = number of unmarked j with i in S_j: j in the block of i, or j in a later block with j
  // in S_i (counted above). The pairing works through a natural ordering from its start, so
  // when the sequential pairing reaches a block the blocks before it are paired and those after
  // it are not: counting the couplings to later blocks only, each block starts as the
  // sequential pairing would meet it. With cuts between grid lines (pairing_block_starts) this
  // gives the unblocked aggregates of the 2D 5-point matrix at 10^6 (8 iterations), where
  // in-block counts gave 10-12, counts across both edges 15, and later-block counts with cuts
  // at exact multiples of block_rows 11 (docs/solver.md, "Pairing in parallel row blocks").
  // Integer counts: the same in any order, so the rows go in parallel (atomic increments when
  // more than one thread runs).
  int threads = 1;
#ifdef _OPENMP
  if (n > detail::kParallelRows) threads = omp_get_max_threads();
#endif
  if (threads > 1) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (index_t j = 0; j < n; ++j) {
      if (marked[j]) continue;
      for (offset_t k = s.row_ptr[j]; k < s.row_ptr[j + 1]; ++k)
        if (strong[k] == kInBlock) {
#pragma omp atomic
          ++m[s.col[k]];
        }
    }
  } else {
    for (index_t j = 0; j < n; ++j) {
      if (marked[j]) continue;
      for (offset_t k = s.row_ptr[j]; k < s.row_ptr[j + 1]; ++k)
        if (strong[k] == kInBlock) ++m[s.col[k]];
    }
  }


  std::vector<index_t> counts(static_cast<std::size_t>(nblocks) + 1, 0);
#pragma omp parallel for schedule(dynamic, 1) if (nblocks > 1 && n > detail::kParallelRows)
  for (index_t b = 0; b < nblocks; ++b)
    counts[b + 1] = pair_block(s, strong, marked, m, starts[b], starts[b + 1], out.aggregate);
  detail::number_block_aggregates(counts, starts, out);
  return out;
}

std::vector<index_t> pairing_block_starts(const CsrView& s, index_t block_rows) {
  const index_t n = s.rows;
  if (block_rows <= 0 || block_rows >= n) return {0, n};
  // crossing(r) = entries (i, j) with i < r <= j; with a symmetric pattern it grows from r to
  // r + 1 by the entries above the diagonal in row r less those below it.
  std::vector<index_t> crossing(static_cast<std::size_t>(n) + 1, 0);
#pragma omp parallel for schedule(static) if (n > detail::kParallelRows)
  for (index_t r = 0; r < n; ++r) {
    index_t below = 0, above = 0;
    for (offset_t k = s.row_ptr[r]; k < s.row_ptr[r + 1]; ++k) {
      below += s.col[k] < r;
      above += s.col[k] > r;
    }
    crossing[r + 1] = above - below;
  }
  for (index_t r = 0; r < n; ++r) crossing[r + 1] += crossing[r];
  std::vector<index_t> starts{0};
  const index_t window = block_rows / 4;
  for (long long target = block_rows; target < n; target += block_rows) {
    const auto t = static_cast<index_t>(target);
    const index_t lo = std::max<index_t>(starts.back() + 1, t - window);
    const index_t hi = std::min<index_t>(n - 1, t + window);
    index_t best = -1;
    for (index_t r = lo; r <= hi; ++r)
      if (best < 0 || crossing[r] < crossing[best] ||
          (crossing[r] == crossing[best] && std::abs(r - t) < std::abs(best - t)))
        best = r;
    if (best > starts.back()) starts.push_back(best);
  }
  if (n - starts.back() < block_rows / 2 && starts.size() > 1) starts.back() = n;  // no sliver
  else starts.push_back(n);
  return starts;
}

Aggregates compose(const Aggregates& first, const Aggregates& second) {
  Aggregates out;
  out.count = second.count;
  detail::assign_large(out.aggregate, first.aggregate.size(), index_t{0});
  for (std::size_t i = 0; i < first.aggregate.size(); ++i) {
    const index_t c = first.aggregate[i];
    out.aggregate[i] = c < 0 ? -1 : second.aggregate[c];
  }
  return out;
}

CsrMatrix galerkin(const CsrView& a, const Aggregates& agg) {
  if (agg.aggregate.size() != static_cast<std::size_t>(a.rows))
    throw Error("galerkin: aggregates of " + std::to_string(agg.aggregate.size()) +
                " rows for a matrix of " + std::to_string(a.rows));
  const index_t nc = agg.count;
  // Members of each aggregate (counting sort), so that coarse rows are built independently.
  std::vector<index_t> ptr(static_cast<std::size_t>(nc) + 1, 0), members;
  for (index_t c : agg.aggregate)
    if (c >= 0) ++ptr[c + 1];
  for (index_t c = 0; c < nc; ++c) ptr[c + 1] += ptr[c];
  members.resize(ptr[nc]);
  {
    std::vector<index_t> next(ptr.begin(), ptr.end() - 1);
    for (index_t i = 0; i < a.rows; ++i)
      if (agg.aggregate[i] >= 0) members[next[agg.aggregate[i]]++] = i;
  }

  CsrMatrix c;
  c.rows = c.cols = nc;
  c.row_ptr.assign(static_cast<std::size_t>(nc) + 1, 0);
  int nthreads = 1;
#ifdef _OPENMP
  if (nc > detail::kParallelRows) nthreads = omp_get_max_threads();
#endif
  // Each thread builds a contiguous range of coarse rows into its own arrays; the ranges are
  // then concatenated. The values do not depend on the split.
  std::vector<std::vector<index_t>> tcol(nthreads);
  std::vector<std::vector<double>> tval(nthreads);
  std::vector<index_t> range(static_cast<std::size_t>(nthreads) + 1);
  for (int t = 0; t <= nthreads; ++t)
    range[t] = static_cast<index_t>(static_cast<long long>(nc) * t / nthreads);
#pragma omp parallel num_threads(nthreads)
  {
    int t = 0;
#ifdef _OPENMP
    t = omp_get_thread_num();
#endif
    std::vector<offset_t> where(nc, -1);  // position of coarse column J in the current row
    auto& col = tcol[t];
    auto& val = tval[t];
    // The fine entries of the range bound its coarse entries: reserved (address space only,
    // touched as filled), so the arrays never move; thread 0's become the coarse matrix's.
    offset_t bound = 0;
    for (index_t m = ptr[range[t]]; m < ptr[range[t + 1]]; ++m)
      bound += a.row_ptr[members[m] + 1] - a.row_ptr[members[m]];
    detail::reserve_large(col, static_cast<std::size_t>(t == 0 ? a.nnz() : bound));
    detail::reserve_large(val, col.capacity());
    for (index_t ic = range[t]; ic < range[t + 1]; ++ic) {
      const std::size_t row_start = col.size();
      for (index_t m = ptr[ic]; m < ptr[ic + 1]; ++m) {
        const index_t i = members[m];
        for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
          const index_t jc = agg.aggregate[a.col[k]];
          if (jc < 0) continue;
          if (where[jc] < static_cast<offset_t>(row_start)) {
            where[jc] = static_cast<offset_t>(col.size());
            col.push_back(jc);
            val.push_back(a.val[k]);
          } else {
            val[where[jc]] += a.val[k];
          }
        }
      }
      // Sort the (short) row by column: insertion sort of (col, val) pairs.
      for (std::size_t p = row_start + 1; p < col.size(); ++p) {
        const index_t cj = col[p];
        const double cv = val[p];
        std::size_t q = p;
        while (q > row_start && col[q - 1] > cj) {
          col[q] = col[q - 1];
          val[q] = val[q - 1];
          --q;
        }
        col[q] = cj;
        val[q] = cv;
      }
      c.row_ptr[ic + 1] = static_cast<offset_t>(col.size() - row_start);
    }
  }
  for (index_t ic = 0; ic < nc; ++ic) c.row_ptr[ic + 1] += c.row_ptr[ic];
  c.col = std::move(tcol[0]);  // within its reserve: no copy
  c.val = std::move(tval[0]);
  c.col.resize(c.row_ptr[nc]);
  c.val.resize(c.row_ptr[nc]);
#pragma omp parallel for num_threads(nthreads) schedule(static, 1)
  for (int t = 1; t < nthreads; ++t) {
    const offset_t base = c.row_ptr[range[t]];
    std::copy(tcol[t].begin(), tcol[t].end(), c.col.begin() + base);
    std::copy(tval[t].begin(), tval[t].end(), c.val.begin() + base);
  }
  return c;
}

}  // namespace pamg
