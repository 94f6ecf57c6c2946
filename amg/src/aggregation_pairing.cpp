// The pairwise matching of one pass (pamg/aggregation.hpp), in parallel row blocks.
//
// Cost (docs/solver.md, "Setup profile"): the walk through the rows in order of their counts
// jumps around the block, so each of its steps is a cache miss unless the block's data is small.
// Each block therefore first copies its strong couplings into a compact graph of its own (block-
// local 4-byte columns and the values of the strong in-block entries only, where the walk read
// 13 bytes of every entry of the row: column, value and a strength mask), counts
// m_i on it without atomics (the block is one thread's), and walks it with the bucket lists and
// the marks of the block alone. One pass over the matrix per block, no matrix-sized mask.
#include <algorithm>
#include <cmath>

#include "block_numbering.hpp"
#include "large_arrays.hpp"
#include "pairing_rows.hpp"
#include "pamg/aggregation.hpp"
#include "pamg/error.hpp"
#include "pamg/huge_vector.hpp"
#include "parallel.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pamg {
namespace {

// A thread's arrays, sized for the largest block it pairs and reused for the next blocks
// (fresh memory costs a page fault per 4 KB page on first touch). The compact graph (col, val)
// has room for every entry of the block and is never initialised: only the pages its strong
// entries reach are touched. It grew by doubling before (zero-filled, copied, and new pages at
// every step: a quarter of the first pass's CPU time on the seed's matrix, session 12).
struct BlockWork {
  std::vector<index_t> ptr, m, key, relabel;
  detail::HugeBuffer<index_t> col;
  detail::HugeBuffer<double> val;
  std::vector<char> marked;
  std::vector<std::vector<index_t>> stack;  // the buckets, one stack of rows per count
};

// Buckets of unmarked rows keyed by their count m_i of unmarked rows that strongly depend on
// them; among equal counts the row inserted last comes out first. Counts only decrease, so the
// minimum is found by a scan that moves down with the decrements and up past empty buckets.
//
// Each bucket is a stack with lazy deletion: a decrement pushes the row onto the next bucket
// and leaves its old entry behind, recognised as stale when popped because the row's key is no
// longer that bucket's (a row enters each bucket at most once: keys only decrease). The top's
// first valid entry is the last row inserted among those present, so rows come out in the
// order of the doubly linked lists this replaces, whose four random accesses per decrement
// (the node, its two neighbours, the new head; 12 bytes a row, past the L2 cache for a 65 536-
// row block) were most of the pairing's time; now a decrement touches key[i] (4 bytes a row)
// and the top of a stack.
class Buckets {
 public:
  Buckets(BlockWork& w, index_t n, index_t max_key) : key_(w.key), stack_(w.stack) {
    if (stack_.size() < static_cast<std::size_t>(max_key) + 1)
      stack_.resize(static_cast<std::size_t>(max_key) + 1);
    for (std::size_t k = 0; k <= static_cast<std::size_t>(max_key); ++k) stack_[k].clear();
    keys_ = max_key + 1;
    key_.assign(static_cast<std::size_t>(n), -1);
  }
  void insert(index_t i, index_t key) {
    key_[i] = key;
    stack_[key].push_back(i);
    min_ = std::min(min_, key);
  }
  void remove(index_t i) { key_[i] = -1; }
  void decrement(index_t i) {
    const index_t key = key_[i];
    if (key <= 0) return;
    insert(i, key - 1);
  }
  // The unmarked row with the smallest count, or -1 when none is left.
  index_t pop_min() {
    for (; min_ < keys_; ++min_) {
      std::vector<index_t>& s = stack_[min_];
      while (!s.empty()) {
        const index_t i = s.back();
        s.pop_back();
        if (key_[i] == min_) {
          key_[i] = -1;
          return i;
        }
      }
    }
    return -1;
  }

 private:
  std::vector<index_t>& key_;
  std::vector<std::vector<index_t>>& stack_;
  index_t keys_ = 0;
  index_t min_ = 0;
};

// The pairing of one block of rows [lo, hi): strong couplings leave the block nowhere, so blocks
// pair independently. Writes block-local aggregate numbers, in the order of their first row, and
// returns their count. excluded: the rows left out (read only: other blocks pair meanwhile);
// any_excluded: whether there is one (else the test per entry is skipped).
index_t pair_block(const CsrView& s, double strength, const std::vector<char>& excluded,
                   bool any_excluded, index_t lo, index_t hi, index_t* aggregate, BlockWork& w) {
  const index_t nb = hi - lo;
  std::fill(aggregate + lo, aggregate + hi, index_t{-1});  // rows left out stay -1
  // Strong set S_i: j with -s_ij >= beta max_k(-s_ik), j not left out; kept when j is in the
  // block (local column, in column order), counted in m_i when j is in a later block.
  w.ptr.resize(static_cast<std::size_t>(nb) + 1);
  w.m.assign(static_cast<std::size_t>(nb), 0);
  // Every entry of a row is written without branches (the strength test is a coin toss per
  // entry on MPS matrices) and the position advanced only for strong ones, so there must be
  // room for the whole row: at most the block's entries in all.
  const auto block_nnz = static_cast<std::size_t>(s.row_ptr[hi] - s.row_ptr[lo]);
  if (w.col.size() < block_nnz) {
    w.col = detail::HugeBuffer<index_t>(block_nnz);
    w.val = detail::HugeBuffer<double>(block_nnz);
  }
  index_t* out_col = w.col.data();
  double* out_val = w.val.data();
  index_t at = 0;
  const auto width = static_cast<unsigned>(nb);
  for (index_t il = 0; il < nb; ++il) {
    const index_t i = lo + il;
    w.ptr[il] = at;
    if (excluded[i]) continue;  // never paired: its strong set is never read
    double most_negative = 0;
    for (offset_t k = s.row_ptr[i]; k < s.row_ptr[i + 1]; ++k)
      if (s.col[k] != i) most_negative = std::min(most_negative, s.val[k]);
    if (most_negative >= 0) continue;
    const double threshold = strength * most_negative;
    index_t later = 0;
    for (offset_t k = s.row_ptr[i]; k < s.row_ptr[i + 1]; ++k) {
      const index_t j = s.col[k];
      const bool strong = j != i && s.val[k] <= threshold && (!any_excluded || !excluded[j]);
      out_col[at] = j - lo;
      out_val[at] = s.val[k];
      at += strong && static_cast<unsigned>(j - lo) < width;
      later += strong && j >= hi;
    }
    w.m[il] = later;
  }
  w.ptr[nb] = at;
  // m_i = number of unmarked j with i in S_j: j in the block (counted here), or j in a later
  // block with j in S_i (counted above). The pairing works through a natural ordering from its
  // start, so when the sequential pairing reaches a block the blocks before it are paired and
  // those after it are not: counting the couplings to later blocks only, each block starts as
  // the sequential pairing would meet it. With cuts between grid lines (pairing_block_starts)
  // this gives the unblocked aggregates of the 2D 5-point matrix at 10^6 (8 iterations), where
  // in-block counts gave 10-12, counts across both edges 15, and later-block counts with cuts at
  // exact multiples of block_rows 11 (docs/solver.md, "Pairing in parallel row blocks").
  for (index_t q = 0; q < at; ++q) ++w.m[w.col[q]];
  index_t max_m = 0;
  w.marked.resize(static_cast<std::size_t>(nb));
  for (index_t il = 0; il < nb; ++il) {
    w.marked[il] = excluded[lo + il];
    if (!w.marked[il]) max_m = std::max(max_m, w.m[il]);
  }
  Buckets buckets(w, nb, max_m);
  // Inserted in reverse so that, among equal counts, rows come out in their natural order.
  for (index_t il = nb - 1; il >= 0; --il)
    if (!w.marked[il]) buckets.insert(il, w.m[il]);

  // A row leaving U lowers the count of every row in its strong set.
  auto mark = [&](index_t il) {
    w.marked[il] = 1;
    buckets.remove(il);
    for (index_t q = w.ptr[il]; q < w.ptr[il + 1]; ++q) {
      const index_t j = w.col[q];
      if (w.marked[j]) continue;
      buckets.decrement(j);
      // The rows whose counts fall are the next ones popped: fetch their strong sets now.
      __builtin_prefetch(w.col.data() + w.ptr[j]);
      __builtin_prefetch(w.val.data() + w.ptr[j]);
    }
  };

  index_t count = 0;
  index_t* agg = aggregate + lo;
  for (index_t il = buckets.pop_min(); il >= 0; il = buckets.pop_min()) {
    // Partner: the unmarked strong neighbour with the most negative coupling (the first in
    // column order among equals). Selects, not branches: whether a neighbour is still unmarked
    // is a coin toss, and this loop was the pairing's largest cost (a quarter of it by perf).
    index_t partner = -1;
    double best = 0;
    for (index_t q = w.ptr[il]; q < w.ptr[il + 1]; ++q) {
      const index_t j = w.col[q];
      const double v = w.val[q];
      const bool better = (w.marked[j] == 0) & (v < best);
      best = better ? v : best;
      partner = better ? j : partner;
    }
    agg[il] = count;
    mark(il);
    if (partner >= 0) {
      agg[partner] = count;
      mark(partner);
    }
    ++count;
  }
  // Number the aggregates in the order of their first row, so that the coarse matrix keeps the
  // locality of the fine ordering (the order of the pairing loop jumps around the matrix).
  w.relabel.assign(static_cast<std::size_t>(count), -1);
  index_t next = 0;
  for (index_t il = 0; il < nb; ++il) {
    index_t& c = agg[il];
    if (c < 0) continue;
    if (w.relabel[c] < 0) w.relabel[c] = next++;
    c = w.relabel[c];
  }
  return count;
}

}  // namespace

index_t pairing_block_rows(index_t rows, index_t block_rows) {
  // 16 384: on the seed's level 0 blocks of this size cost 2 iterations (11 against 9, docs/
  // solver.md, "Setup, fifth round"); on its coarse levels, where one block of 65 536 rows was
  // the whole level (one thread pairing 63 000 rows while the other waited), the iterations
  // stayed (solver log, "Session 13: the setup at 2 threads (par13)").
  constexpr index_t kMinBlockRows = 16384;
  if (block_rows <= 0 || rows <= detail::kParallelRows ||
      static_cast<long long>(rows) >= 3LL * block_rows)
    return block_rows;
  return std::min(block_rows, std::max(kMinBlockRows, rows / 4));
}

namespace detail {

std::vector<index_t> starts_from_crossing(std::span<index_t> step, index_t block_rows) {
  const auto n = static_cast<index_t>(step.size());
  // In place: step[r] becomes crossing(r + 1), so crossing(r) = step[r - 1] for r >= 1 (every
  // cut is past row 0).
  for (index_t r = 1; r < n; ++r) step[r] += step[r - 1];
  const auto crossing = [&](index_t r) { return step[r - 1]; };
  std::vector<index_t> starts{0};
  const index_t window = block_rows / 4;
  for (long long target = block_rows; target < n; target += block_rows) {
    const auto t = static_cast<index_t>(target);
    const index_t lo = std::max<index_t>(starts.back() + 1, t - window);
    const index_t hi = std::min<index_t>(n - 1, t + window);
    index_t best = -1;
    for (index_t r = lo; r <= hi; ++r)
      if (best < 0 || crossing(r) < crossing(best) ||
          (crossing(r) == crossing(best) && std::abs(r - t) < std::abs(best - t)))
        best = r;
    if (best > starts.back()) starts.push_back(best);
  }
  if (n - starts.back() < block_rows / 2 && starts.size() > 1) starts.back() = n;  // no sliver
  else starts.push_back(n);
  return starts;
}

}  // namespace detail

Aggregates pairwise_aggregation(const CsrView& a, const AggregationParams& p,
                                bool exclude_dominant, bool symmetric) {
  const index_t n = a.rows;
  if (p.block_rows < 0) throw Error("aggregation: block_rows must be >= 0");
  CsrMatrix sym_storage;
  if (!symmetric) sym_storage = symmetric_part(a);
  const CsrView s = symmetric ? a : sym_storage.view();

  Aggregates out;
  detail::assign_large(out.aggregate, n, index_t{-1});
  std::vector<char> excluded = detail::large_vector<char>(n, 0);

  // One pass over the rows for two things (each was a pass of its own, about one fine SpMV each
  // on the seed's matrix): the rows left out, strongly diagonally dominant (a_ii >= delta
  // sum_j |a_ij|, which includes rows without off-diagonal entries: Dirichlet rows kept in the
  // system), and the crossing counts that place the block cuts (pairing_block_starts), held
  // in the aggregate numbers until the cuts are placed (pair_block then writes every row of its
  // block): a 4 MB array less to touch on the seed's matrix, 1 000 page faults in a fresh process.
  const bool blocked = p.block_rows > 0 && p.block_rows < n;
  const std::span<index_t> crossing(out.aggregate);
  bool any_excluded = false;
  if (exclude_dominant || blocked) {
#pragma omp parallel for schedule(static) reduction(|| : any_excluded) \
    if (n > detail::kParallelRows)
    for (index_t i = 0; i < n; ++i) {
      if (exclude_dominant) {
        const detail::RowScan r = detail::scan_row(a, i, p.diagonal_dominance);
        if (r.dominant) {
          excluded[i] = 1;
          any_excluded = true;
        }
        if (blocked) crossing[i] = symmetric ? r.crossing : detail::crossing_step(s, i);
      } else if (blocked) {
        crossing[i] = detail::crossing_step(s, i);
      }
    }
  }

  // Blocks of rows, set by the parameter and the matrix and never by the thread count, pair
  // independently and in parallel: the aggregates are the same at any number of threads.
  const std::vector<index_t> starts =
      blocked ? detail::starts_from_crossing(crossing, p.block_rows) : std::vector<index_t>{0, n};
  const auto nblocks = static_cast<index_t>(starts.size()) - 1;
  const bool parallel = nblocks > 1 && n > detail::kParallelRows;
  int threads = 1;
#ifdef _OPENMP
  if (parallel) threads = omp_get_max_threads();
#endif
  std::vector<BlockWork> work(static_cast<std::size_t>(threads));
  std::vector<index_t> counts(static_cast<std::size_t>(nblocks) + 1, 0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (parallel)
  for (index_t b = 0; b < nblocks; ++b) {
    int t = 0;
#ifdef _OPENMP
    t = omp_get_thread_num();
#endif
    counts[b + 1] = pair_block(s, p.strength, excluded, any_excluded, starts[b], starts[b + 1],
                               out.aggregate.data(), work[t]);
  }
  detail::number_block_aggregates(counts, starts, out);
  return out;
}

std::vector<index_t> pairing_block_starts(const CsrView& s, index_t block_rows) {
  const index_t n = s.rows;
  if (block_rows <= 0 || block_rows >= n) return {0, n};
  std::vector<index_t> step(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static) if (n > detail::kParallelRows)
  for (index_t r = 0; r < n; ++r) step[r] = detail::crossing_step(s, r);
  return detail::starts_from_crossing(step, block_rows);
}

}  // namespace pamg
