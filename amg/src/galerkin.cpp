// The Galerkin coarse matrix of piecewise-constant prolongation (pamg/aggregation.hpp).
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "large_arrays.hpp"
#include "pamg/aggregation.hpp"
#include "pamg/error.hpp"
#include "pamg/huge_vector.hpp"
#include "parallel.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pamg {
namespace {

// Appends n entries to a coarse matrix's array or to a thread's (ThreadArray below).
template <class T>
void append(std::vector<T>& v, const T* p, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) v.push_back(p[k]);  // inline: a memmove call per row cost more
}

// Sorts a scratch row of n (col, val) pairs by column in place: insertion sort.
inline void insertion_sort(index_t* sc, double* sv, offset_t n) {
  for (offset_t p = 1; p < n; ++p) {
    const index_t cj = sc[p];
    const double cv = sv[p];
    offset_t q = p;
    while (q > 0 && sc[q - 1] > cj) {
      sc[q] = sc[q - 1];
      sv[q] = sv[q - 1];
      --q;
    }
    sc[q] = cj;
    sv[q] = cv;
  }
}

constexpr offset_t kRankSortMax = 32, kSortPad = 32;
constexpr index_t kPrefetchRows = 16;  // the prefetch distance of both kernels, in coarse rows

// The first cache lines (24 entries: most rows of particle matrices, every row of a stencil) of
// the columns and values of coarse row ic's fine rows, which both kernels read kPrefetchRows later.
inline void prefetch_member_rows(const index_t* first, const index_t* member,
                                 const offset_t* row_ptr, const index_t* fine_col,
                                 const double* fine_val, index_t ic) {
  for (index_t m = first[ic]; m < first[ic + 1]; ++m) {
    const offset_t k0 = row_ptr[member[m]];
    __builtin_prefetch(fine_col + k0);
    __builtin_prefetch(fine_col + k0 + 16);
    __builtin_prefetch(fine_val + k0);
    __builtin_prefetch(fine_val + k0 + 8);
    __builtin_prefetch(fine_val + k0 + 16);
  }
}

// Coarse rows [begin, end) appended to col/val, each sorted by column; their lengths go to
// len[ic]. where[J] is the position of coarse column J in col if J is in the current row; any
// value below col.size() at the row's start is stale (an earlier row), so where needs setting
// to -1 once per call, not per row. A row's entries are summed in fine-row, then fine-column
// order whichever thread builds it: the coarse matrix does not depend on the thread count.
//
// Each row is built in a small scratch row (L1-resident), then sorted there (insertion sort)
// and appended. For grid stencils (use_dense): their rows are short and nearly sorted, and
// whether a fine entry starts a coarse entry is a branch the predictor learns there (2D
// 5-point: 0.024 s against 0.033 s for the selects of session 12; build_rows_dense took twice
// this kernel's time on the 2D 5-point pair product, session 16).
template <class ColArray, class ValArray>
void build_rows(const CsrView& a, const Aggregates& agg, const std::vector<index_t>& ptr,
                const std::vector<index_t>& members, index_t begin, index_t end,
                std::vector<offset_t>& where_array, ColArray& col, ValArray& val, offset_t* len) {
  // Raw pointers: through the references, the compiler reloaded every array's address after
  // each push_back (it may allocate), 20 % slower at 1 thread than the former local arrays.
  const offset_t* row_ptr = a.row_ptr.data();
  const index_t* fine_col = a.col.data();
  const double* fine_val = a.val.data();
  const index_t* aggregate = agg.aggregate.data();
  const index_t* first = ptr.data();
  const index_t* member = members.data();
  offset_t* where = where_array.data();
  thread_local std::vector<index_t> scratch_col;
  thread_local std::vector<double> scratch_val;
  for (index_t ic = begin; ic < end; ++ic) {
    // A coarse row's partner is anywhere up to a grid line or two away and its entries come
    // from memory. The seed's products, best of 15 calls (log, "Session 12: the Galerkin
    // kernel"): fine -> pairs 0.097-0.099 s CPU (main), 0.082-0.089 (rank sort), 0.075-0.078
    // (and this prefetch); pairs -> quads 0.042-0.043, 0.039-0.041, 0.032-0.034.
    if (ic + kPrefetchRows < end)
      prefetch_member_rows(first, member, row_ptr, fine_col, fine_val, ic + kPrefetchRows);
    const auto row_start = static_cast<offset_t>(col.size());
    offset_t bound = 0;
    for (index_t m = first[ic]; m < first[ic + 1]; ++m)
      bound += row_ptr[member[m] + 1] - row_ptr[member[m]];
    if (static_cast<std::size_t>(bound + kSortPad) >= scratch_col.size()) {
      scratch_col.resize(static_cast<std::size_t>(bound + kSortPad) + 1);
      scratch_val.resize(static_cast<std::size_t>(bound + kSortPad) + 1);
    }
    index_t* sc = scratch_col.data();
    double* sv = scratch_val.data();
    offset_t n = 0;
    for (index_t m = first[ic]; m < first[ic + 1]; ++m) {
      const index_t i = member[m];
      const offset_t row_end = row_ptr[i + 1];  // a local: else reloaded after every store
      for (offset_t k = row_ptr[i]; k < row_end; ++k) {
        const index_t jc = aggregate[fine_col[k]];
        if (jc < 0) continue;  // rows left out: rare, a predictable branch
        const offset_t w = where[jc] - row_start;
        if (w < 0) {
          where[jc] = row_start + n;
          sc[n] = jc;
          sv[n++] = fine_val[k];
        } else {
          sv[w] += fine_val[k];
        }
      }
    }
    insertion_sort(sc, sv, n);
    append(col, sc, static_cast<std::size_t>(n));
    append(val, sv, static_cast<std::size_t>(n));
    len[ic] = n;
  }
}

#if defined(__SSE2__)
// Rank sort of a row's n <= 4 Vectors columns sc (distinct: one entry per coarse column) into
// out_col: each entry's place is the number of smaller columns, counted four at a time without
// branches (an insertion sort's loop exits are mispredicted on particle matrices: the seed's
// fine -> pairs product moves 1.4 of a coarse row's 10.7 entries, 4.2 places in all; log,
// "Session 12: the Galerkin kernel"). Each column's sum goes from acc to out_val and its slot is
// reset to +0.0. sc must have room for 4 Vectors entries (the tail is overwritten).
template <int Vectors>
inline void rank_sort_cols(index_t* sc, offset_t n, index_t* out_col, double* acc,
                           double* out_val) {
  for (offset_t p = n; p < 4 * Vectors; ++p) sc[p] = INT32_MAX;
  __m128i r[Vectors];
  for (int q = 0; q < Vectors; ++q)
    r[q] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(sc + 4 * q));
  for (offset_t p = 0; p < n; ++p) {
    const __m128i b = _mm_set1_epi32(sc[p]);
    __m128i c = _mm_cmplt_epi32(r[0], b);
    for (int q = 1; q < Vectors; ++q) c = _mm_add_epi32(c, _mm_cmplt_epi32(r[q], b));
    c = _mm_add_epi32(c, _mm_shuffle_epi32(c, 0x4e));
    c = _mm_add_epi32(c, _mm_shuffle_epi32(c, 0xb1));
    const int rank = -_mm_cvtsi128_si32(c);
    out_col[rank] = sc[p];
    out_val[rank] = acc[sc[p]];
    acc[sc[p]] = 0.0;
  }
}
#endif

// A thread's scratch for the rows it builds in one galerkin() call. where: build_rows' marker
// (n entries of -1). For build_rows_dense, acc[J] the sum of coarse column J in the row being
// built (+0.0 outside it: each row resets what it used) and tag[J] the last row that met J
// (-1 at the call's start; each coarse row is built once in a call, so an older tag is never
// the current row's). Kept between calls: a fresh 2-4 MB array costs a page fault per 4 KB page
// (about 13 us each on the project's VMs), and an OpenMP worker's allocation (another malloc
// arena) got fresh pages on every call (docs/solver.md).
struct RowScratch {
  std::vector<offset_t> where;
  std::vector<index_t> tag;
  std::vector<double> acc;
};
RowScratch& row_scratch(bool dense, index_t n) {
  thread_local RowScratch s;
  const auto size = static_cast<std::size_t>(n);
  if (dense) {
    s.tag.assign(size, -1);
    if (s.acc.size() < size) s.acc.resize(size, 0.0);
  } else {
    s.where.assign(size, -1);
  }
  return s;
}

// build_rows for particle matrices (use_dense), the same rows bitwise: each fine entry adds to
// acc[J] of its coarse column J (slots start at +0.0, so a new entry's sum is +0.0 + a_ij, as
// build_rows' first term), and a column met for the first time in the row (tag) is listed;
// the list is then rank-sorted with each column's sum taken from acc and its slot reset. No
// branch on the data per entry. The session-12 kernel kept each row's sums in a scratch row and
// its places in a marker of 8 bytes a column (4 stores and a load for each entry, and a sort
// carrying the values): the seed's fine -> pairs product 0.059 s CPU, 0.048-0.050 s with this;
// pairs -> quads 0.026-0.027 s, 0.022-0.024 s (pamg-bench-pairing, best of 5, session 16).
template <class ColArray, class ValArray>
void build_rows_dense(const CsrView& a, const Aggregates& agg, const std::vector<index_t>& ptr,
                      const std::vector<index_t>& members, index_t begin, index_t end,
                      RowScratch& d, ColArray& col, ValArray& val, offset_t* len) {
  const offset_t* row_ptr = a.row_ptr.data();
  const index_t* fine_col = a.col.data();
  const double* fine_val = a.val.data();
  const index_t* aggregate = agg.aggregate.data();
  const index_t* first = ptr.data();
  const index_t* member = members.data();
  index_t* tag = d.tag.data();
  double* acc = d.acc.data();
  thread_local std::vector<index_t> scratch_col, sorted_col;
  thread_local std::vector<double> sorted_val;
  for (index_t ic = begin; ic < end; ++ic) {
    if (ic + kPrefetchRows < end)
      prefetch_member_rows(first, member, row_ptr, fine_col, fine_val, ic + kPrefetchRows);
    offset_t bound = 0;
    for (index_t m = first[ic]; m < first[ic + 1]; ++m)
      bound += row_ptr[member[m] + 1] - row_ptr[member[m]];
    if (static_cast<std::size_t>(bound + kSortPad) >= scratch_col.size()) {
      scratch_col.resize(static_cast<std::size_t>(bound + kSortPad) + 1);
      sorted_col.resize(scratch_col.size());
      sorted_val.resize(scratch_col.size());
    }
    index_t* sc = scratch_col.data();
    offset_t n = 0;
    for (index_t m = first[ic]; m < first[ic + 1]; ++m) {
      const index_t i = member[m];
      const offset_t row_end = row_ptr[i + 1];
      for (offset_t k = row_ptr[i]; k < row_end; ++k) {
        const index_t jc = aggregate[fine_col[k]];
        if (jc < 0) continue;
        const index_t seen = tag[jc];
        tag[jc] = ic;
        sc[n] = jc;
        n += seen != ic;
        acc[jc] += fine_val[k];
      }
    }
    index_t* oc = sorted_col.data();
    double* ov = sorted_val.data();
#if defined(__SSE2__)
    if (n <= 16) rank_sort_cols<4>(sc, n, oc, acc, ov);
    else if (n <= kRankSortMax) rank_sort_cols<8>(sc, n, oc, acc, ov);
    else
#endif
    {
      // Insertion sort: the rows of a particle matrix come nearly sorted.
      for (offset_t p = 0; p < n; ++p) {
        const index_t cj = sc[p];
        offset_t q = p;
        for (; q > 0 && oc[q - 1] > cj; --q) oc[q] = oc[q - 1];
        oc[q] = cj;
      }
      for (offset_t p = 0; p < n; ++p) {
        ov[p] = acc[oc[p]];
        acc[oc[p]] = 0.0;
      }
    }
    append(col, oc, static_cast<std::size_t>(n));
    append(val, ov, static_cast<std::size_t>(n));
    len[ic] = n;
  }
}

// build_rows_dense where whether a fine entry starts a coarse entry is a coin toss: on particle
// matrices, whose rows are long (the seed's MPS 2D: 13.1 entries a row, its pair matrix 10.7,
// 3D 7-point's pair matrix about 10), not on grid stencils (5 and 7 entries, the 2D pair matrix
// about 8, all faster with build_rows' branch). Measured so; the row length is the proxy, not
// the cause.
bool use_dense(const CsrView& a) { return a.nnz() >= 10 * static_cast<offset_t>(a.rows); }

template <class ColArray, class ValArray>
void build_rows_any(bool dense, const CsrView& a, const Aggregates& agg,
                    const std::vector<index_t>& ptr, const std::vector<index_t>& members,
                    index_t begin, index_t end, RowScratch& scratch, ColArray& col,
                    ValArray& val, offset_t* len) {
  if (dense) build_rows_dense(a, agg, ptr, members, begin, end, scratch, col, val, len);
  else build_rows(a, agg, ptr, members, begin, end, scratch.where, col, val, len);
}

// A thread's output arrays: capacity for n entries in huge pages (detail::huge_page_alloc:
// 2 MB-aligned, so no partial first huge page of 4 KB faults), not initialised, no capacity
// check per entry (the fine entries bound the coarse ones).
template <class T>
class ThreadArray {
 public:
  explicit ThreadArray(std::size_t n)
      : data_(static_cast<T*>(detail::huge_page_alloc(std::max<std::size_t>(n, 1) * sizeof(T)))) {}
  std::size_t size() const { return size_; }
  void append(const T* p, std::size_t n) {
    std::copy(p, p + n, data_.get() + size_);
    size_ += n;
  }
  const T* data() const { return data_.get(); }

 private:
  struct Free {
    void operator()(T* p) const { detail::huge_page_free(p); }
  };
  std::unique_ptr<T[], Free> data_;
  std::size_t size_ = 0;
};

template <class T>
void append(ThreadArray<T>& v, const T* p, std::size_t n) {
  v.append(p, n);
}

}  // namespace

CsrMatrix galerkin(const CsrView& a, const Aggregates& agg) {
  if (agg.aggregate.size() != static_cast<std::size_t>(a.rows))
    throw Error("galerkin: aggregates of " + std::to_string(agg.aggregate.size()) +
                " rows for a matrix of " + std::to_string(a.rows));
  const index_t nc = agg.count;
  const bool dense = use_dense(a);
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
  offset_t* len = c.row_ptr.data() + 1;
  // Parallel by the fine rows, whose entries are the work (a coarse row costs the entries of
  // its members' rows): by the coarse rows, the product of a 63 000-row level into 32 000 pairs
  // ran on one thread (session 13; the result does not depend on the thread count either way).
  int nthreads = 1;
#ifdef _OPENMP
  if (a.rows > detail::kParallelRows && nc > 1) nthreads = omp_get_max_threads();
#endif
  // The fine entries bound the coarse entries: arrays reserved at the fine nnz (address space,
  // advised for huge pages, touched only as filled) never move. Thread 0 builds straight into
  // the coarse matrix's.
  detail::reserve_large(c.col, static_cast<std::size_t>(a.nnz()));
  detail::reserve_large(c.val, c.col.capacity());
  if (nthreads == 1) {
    build_rows_any(dense, a, agg, ptr, members, 0, nc, row_scratch(dense, nc), c.col, c.val, len);
    for (index_t ic = 0; ic < nc; ++ic) c.row_ptr[ic + 1] += c.row_ptr[ic];
    return c;
  }
  // Several threads: chunks of coarse rows, thread 0 taking them from the front into the coarse
  // matrix, the others from the back into their own arrays, until they meet; the back chunks
  // are then appended (a copy of the others' share only). Not one fixed half per thread: on
  // these shared 2-core machines one thread is often slowed by another process, and the region
  // then took as long as its slower half (docs/solver.md).
  const index_t nchunks = std::min<index_t>(nc, 16 * static_cast<index_t>(nthreads));
  auto chunk_begin = [&](index_t k) {
    return static_cast<index_t>(static_cast<long long>(nc) * k / nchunks);
  };
  // A chunk is built by whoever first sets its flag. Thread 0 stops at the first chunk already
  // taken, a back thread at the first it finds taken: every chunk is built exactly once, and
  // those from front_end on by the back threads.
  std::vector<std::atomic<bool>> taken(static_cast<std::size_t>(nchunks));
  std::atomic<index_t> back{nchunks};
  index_t front_end = 0;
  std::vector<int> owner(static_cast<std::size_t>(nchunks));
  std::vector<std::size_t> start(static_cast<std::size_t>(nchunks));  // in the owner's arrays
  std::vector<std::unique_ptr<ThreadArray<index_t>>> tcol(nthreads);
  std::vector<std::unique_ptr<ThreadArray<double>>> tval(nthreads);
#pragma omp parallel num_threads(nthreads)
  {
    int t = 0;
#ifdef _OPENMP
    t = omp_get_thread_num();
#endif
    RowScratch& scratch = row_scratch(dense, nc);
    if (t == 0) {
      index_t k = 0;
      for (; k < nchunks && !taken[k].exchange(true); ++k)
        build_rows_any(dense, a, agg, ptr, members, chunk_begin(k), chunk_begin(k + 1), scratch,
                       c.col, c.val, len);
      front_end = k;
    } else {
      tcol[t] = std::make_unique<ThreadArray<index_t>>(static_cast<std::size_t>(a.nnz()));
      tval[t] = std::make_unique<ThreadArray<double>>(static_cast<std::size_t>(a.nnz()));
      for (index_t k; (k = back.fetch_sub(1) - 1) >= 0 && !taken[k].exchange(true);) {
        owner[k] = t;
        start[k] = tcol[t]->size();
        build_rows_any(dense, a, agg, ptr, members, chunk_begin(k), chunk_begin(k + 1), scratch,
                       *tcol[t], *tval[t], len);
      }
    }
  }
  for (index_t ic = 0; ic < nc; ++ic) c.row_ptr[ic + 1] += c.row_ptr[ic];
  for (index_t k = front_end; k < nchunks; ++k) {
    const auto n =
        static_cast<std::size_t>(c.row_ptr[chunk_begin(k + 1)] - c.row_ptr[chunk_begin(k)]);
    const index_t* col = tcol[owner[k]]->data() + start[k];
    const double* val = tval[owner[k]]->data() + start[k];
    c.col.insert(c.col.end(), col, col + n);
    c.val.insert(c.val.end(), val, val + n);
  }
  return c;
}

}  // namespace pamg
