// The fused kernels of the K-cycle (see cycle_kernels.hpp).
#include "pamg/cycle_kernels.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <new>

#include "large_arrays.hpp"
#include "pamg/error.hpp"
#include "parallel.hpp"
#include "row_dot.hpp"
#include "sweep_order.hpp"

namespace pamg {

namespace detail {

void* huge_page_alloc(std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  void* p = nullptr;
  if (bytes >= 2 * kHuge) {
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    p = std::aligned_alloc(kHuge, rounded);
    if (p != nullptr) advise_huge_pages(p, rounded);
  } else {
    p = std::malloc(bytes > 0 ? bytes : 1);
  }
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void huge_page_free(void* p) noexcept { std::free(p); }

}  // namespace detail

double RestrictedUpper::bytes() const {
  const double value_bytes = val32.empty() ? sizeof(double) : sizeof(float);
  return static_cast<double>(nnz()) * (value_bytes + sizeof(index_t)) +
         static_cast<double>(row_ptr.size()) * sizeof(offset_t);
}

RestrictedUpper restricted_upper(const CsrView& a, std::span<const float> val32,
                                 const SmootherBlocks& sb, std::span<const index_t> members_ptr,
                                 std::span<const index_t> members,
                                 std::span<std::uint32_t> first_ranges) {
  if (members_ptr.empty()) throw Error("restricted_upper: no aggregates");
  if (!first_ranges.empty() && first_ranges.size() != 2 * static_cast<std::size_t>(a.rows))
    throw Error("restricted_upper: the first-sweep ranges do not match the matrix");
  std::uint32_t* ranges = first_ranges.empty() ? nullptr : first_ranges.data();
  if (!val32.empty() && static_cast<offset_t>(val32.size()) != a.nnz())
    throw Error("restricted_upper: the float values do not match the matrix");
  const index_t n = a.rows;
  const index_t nc = static_cast<index_t>(members_ptr.size()) - 1;
  const detail::SweepOrder order(sb);  // relaxed after row i: order.later(i, j)
  auto later = [&](index_t i, index_t j) { return order.later(i, j); };
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  // With float values the sweep divides by the double a_ii but the unfused residual reads the
  // float one: r_i = (a_ii - a32_ii) x_i - (U x)_i. That diagonal term (a relative 6e-8) is kept
  // as one more entry, so that the fused residual is the unfused one up to the order of the sums.
  const bool single = !val32.empty();
  auto diagonal_rounding = [&](index_t i, offset_t k) {
    return single && col[k] == i ? a.val[k] - static_cast<double>(val32[k]) : 0.0;
  };
  const bool parallel = n > detail::kParallelRows;
  // Each aggregate's row holds its rows' later entries one after the other, in member order:
  // columns are not merged, so that the rows of A are read once in order (twice: count, copy)
  // and each row's entries go to a place known in advance. Merging them per column saved 41 % of
  // the entries on the seed's matrix, but needs a search per entry and built 1.4x slower.
  // Written before read (the count of every row): not initialised.
  detail::HugeBuffer<offset_t> start(static_cast<std::size_t>(n));
  // A row is "plain" when its columns are sorted, all in its own block and its diagonal is there
  // once: then its later entries are exactly those after the diagonal, its first-sweep range is
  // the entries before it, and the copy pass copies one run (kPlainNone: not plain, the general
  // loops). Most rows of a particle matrix are (blocks of 16384 rows): the tests per entry are
  // branch-free, where the general loops' branch on j > i missed about twice a row.
  constexpr std::uint32_t kPlainNone = ~std::uint32_t{0};
  detail::HugeBuffer<std::uint32_t> diag_at(static_cast<std::size_t>(n));
  const index_t br = order.block_rows();
#pragma omp parallel for schedule(static) if (parallel)
  for (index_t i = 0; i < n; ++i) {
    const index_t lo = i / br * br;
    const offset_t b = rp[i], e = rp[i + 1];
    bool plain = true;
    index_t prev = lo - 1;  // below every column in the block
    offset_t d = b, diagonals = 0;
    for (offset_t k = b; k < e; ++k) {
      const index_t j = col[k];
      plain &= j > prev && static_cast<std::uint64_t>(j - lo) < static_cast<std::uint64_t>(br);
      prev = j;
      diagonals += j == i;
      d = j == i ? k : d;
    }
    if (plain && diagonals == 1) {
      diag_at[i] = static_cast<std::uint32_t>(d - b);
      start[i] = (e - d - 1) + (single && a.val[d] != static_cast<double>(val32[d]) ? 1 : 0);
      if (ranges != nullptr) {
        ranges[2 * static_cast<std::size_t>(i)] = 0;
        ranges[2 * static_cast<std::size_t>(i) + 1] = static_cast<std::uint32_t>(d - b);
      }
      continue;
    }
    diag_at[i] = kPlainNone;
    // Values read only at the diagonal: the count is a pass over the columns alone (reading
    // both value arrays at every entry made this pass as slow as the copy).
    // The first sweep's range (first_sweep_ranges) from the same test, when asked for.
    offset_t count = 0;
    detail::FirstRange range(b);
    for (offset_t k = b; k < e; ++k) {
      const index_t j = col[k];
      if (j == i) {
        count += single && a.val[k] != static_cast<double>(val32[k]) ? 1 : 0;
      } else if (later(i, j)) {
        ++count;
      } else {
        range.add(k);
      }
    }
    start[i] = count;
    if (ranges != nullptr) range.store(ranges, i);
  }
  RestrictedUpper ru;
  ru.rows = nc;
  ru.cols = a.cols;
  ru.row_ptr.assign(static_cast<std::size_t>(nc) + 1, 0);
  std::vector<char> member(static_cast<std::size_t>(n), 0);
  offset_t at = 0;
  for (index_t c = 0; c < nc; ++c) {
    for (index_t m = members_ptr[c]; m < members_ptr[c + 1]; ++m) {
      const offset_t count = start[members[m]];
      start[members[m]] = at;
      member[members[m]] = 1;
      at += count;
    }
    ru.row_ptr[c + 1] = at;
  }
  ru.col.resize(at);
  (single ? ru.val32.resize(at) : ru.val.resize(at));
  index_t* out_col = ru.col.data();
  double* out_val = ru.val.data();
  float* out_val32 = ru.val32.data();
#pragma omp parallel for schedule(static) if (parallel)
  for (index_t i = 0; i < n; ++i) {
    if (!member[i]) continue;
    offset_t e = start[i];
    if (diag_at[i] != kPlainNone) {  // the rounding of the diagonal, then the run after it
      const offset_t d = rp[i] + diag_at[i];
      if (const double r = diagonal_rounding(i, d); r != 0) {
        out_col[e] = i;
        out_val32[e++] = static_cast<float>(r);
      }
      const offset_t run = rp[i + 1] - d - 1;
      std::copy_n(col + d + 1, run, out_col + e);
      if (single) {
        const float* v = val32.data() + d + 1;
        for (offset_t q = 0; q < run; ++q) out_val32[e + q] = -v[q];
      } else {
        const double* v = a.val.data() + d + 1;
        for (offset_t q = 0; q < run; ++q) out_val[e + q] = -v[q];
      }
      continue;
    }
    for (offset_t k = rp[i]; k < rp[i + 1]; ++k) {
      if (col[k] == i) {  // never later than itself; kept only for its rounding
        if (const double d = diagonal_rounding(i, k); d != 0) {
          out_col[e] = i;
          out_val32[e++] = static_cast<float>(d);
        }
        continue;
      }
      if (!later(i, col[k])) continue;
      out_col[e] = col[k];
      if (single)
        out_val32[e] = -val32[k];
      else
        out_val[e] = -a.val[k];
      ++e;
    }
  }
  return ru;
}

namespace {

template <class V>
void restrict_impl(const RestrictedUpper& ru, const V* val, const double* x, double* rc) {
  const offset_t* rp = ru.row_ptr.data();
  const index_t* col = ru.col.data();
  const index_t nc = ru.rows;
  // Parallel as the fine level's loops (the columns are fine rows): parallel.hpp.
#pragma omp parallel for schedule(static) if (ru.cols > detail::kParallelRows)
  for (index_t c = 0; c < nc; ++c) {
    rc[c] = detail::row_sum<false>(0.0, val, col, x, rp[c], rp[c + 1]);
  }
}

template <class V>
void spmv_dots_impl(const CsrView& a, const V* val, const double* x, double* y,
                    const DotPair* pr, std::size_t np, double* out) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  detail::chunked_sums(static_cast<std::size_t>(a.rows), kDotChunk, np, out,
                       [&](std::size_t b, std::size_t e, double* part) {
    for (std::size_t i = b; i < e; ++i) {
      y[i] = detail::row_sum<false>(0.0, val, col, x, rp[i], rp[i + 1]);
    }
    for (std::size_t p = 0; p < np; ++p) {  // the chunk of y is still in cache
      const double* u = pr[p].x.data();
      const double* w = pr[p].y.data();
      double s = 0.0;
      for (std::size_t i = b; i < e; ++i) s += u[i] * w[i];
      part[p] = s;
    }
  });
}

}  // namespace

void restrict_after_forward_sweep(const RestrictedUpper& ru, std::span<const double> x,
                                  std::span<double> rc) {
  if (x.size() != static_cast<std::size_t>(ru.cols) ||
      rc.size() != static_cast<std::size_t>(ru.rows))
    throw Error("restrict_after_forward_sweep: vector sizes do not match");
  if (ru.val32.empty())
    restrict_impl(ru, ru.val.data(), x.data(), rc.data());
  else
    restrict_impl(ru, ru.val32.data(), x.data(), rc.data());
}

void prolongate_add(std::span<const index_t> aggregate, double c1, std::span<const double> v,
                    double c2, std::span<const double> d, std::span<double> x) {
  const index_t* agg = aggregate.data();
  const double* vp = v.data();
  const double* dp = d.data();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(x.size());
  if (!d.empty()) {
#pragma omp parallel for schedule(static) if (n > detail::kParallelRows)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (agg[i] >= 0) x[i] += c1 * vp[agg[i]] + c2 * dp[agg[i]];
  } else if (c1 == 1.0) {
#pragma omp parallel for schedule(static) if (n > detail::kParallelRows)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (agg[i] >= 0) x[i] += vp[agg[i]];
  } else {
#pragma omp parallel for schedule(static) if (n > detail::kParallelRows)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      if (agg[i] >= 0) x[i] += c1 * vp[agg[i]];
  }
}

void spmv_dots(const CsrView& a, std::span<const float> val32, std::span<const double> x,
               std::span<double> y, std::initializer_list<DotPair> pairs, double* out) {
  if (pairs.size() > 8) throw Error("spmv_dots: at most 8 pairs");
  if (val32.empty())
    spmv_dots_impl(a, a.val.data(), x.data(), y.data(), pairs.begin(), pairs.size(), out);
  else
    spmv_dots_impl(a, val32.data(), x.data(), y.data(), pairs.begin(), pairs.size(), out);
}

}  // namespace pamg
