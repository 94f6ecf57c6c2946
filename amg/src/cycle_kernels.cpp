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
  const double col_bytes = col16.empty() ? sizeof(index_t) : sizeof(std::int16_t);
  return static_cast<double>(nnz()) * (value_bytes + col_bytes) +
         static_cast<double>(row_ptr.size()) * sizeof(offset_t) +
         static_cast<double>(base.size()) * sizeof(index_t);
}

// restricted_upper(): restricted_upper.cpp.

namespace {

template <detail::RowForm Form, class V>
void restrict_rows(const RestrictedUpper& ru, const V* val, const double* x, double* rc,
                   offset_t lo) {
  const offset_t* rp = ru.row_ptr.data();
  const index_t nc = ru.rows;
  // Parallel as the fine level's loops (the columns are fine rows): parallel.hpp.
  if (!ru.col16.empty()) {  // row c's columns relative to base[c]: x from there
    const std::int16_t* col16 = ru.col16.data();
    const index_t* base = ru.base.data();
#pragma omp parallel for schedule(static) if (ru.cols > detail::kParallelRows)
    for (index_t c = 0; c < nc; ++c)
      rc[c] = detail::row_sum_as<false, Form>(0.0, val, col16, x + base[c], rp[c], rp[c + 1], lo);
    return;
  }
  const index_t* col = ru.col.data();
#pragma omp parallel for schedule(static) if (ru.cols > detail::kParallelRows)
  for (index_t c = 0; c < nc; ++c) {
    rc[c] = detail::row_sum_as<false, Form>(0.0, val, col, x, rp[c], rp[c + 1], lo);
  }
}

template <class V>
void restrict_impl(const RestrictedUpper& ru, const V* val, const double* x, double* rc) {
  const detail::RowPlan plan = detail::row_plan(ru.row_ptr.data(), ru.rows);
  detail::with_row_form(plan, [&](auto form) {
    restrict_rows<decltype(form)::value>(ru, val, x, rc, plan.lo);
  });
}

template <detail::RowForm Form, class V>
void spmv_dots_rows(const CsrView& a, const V* val, const double* x, double* y,
                    const DotPair* pr, std::size_t np, double* out, offset_t lo) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  detail::chunked_sums(static_cast<std::size_t>(a.rows), kDotChunk, np, out,
                       [&](std::size_t b, std::size_t e, double* part) {
    for (std::size_t i = b; i < e; ++i) {
      y[i] = detail::row_sum_as<false, Form>(0.0, val, col, x, rp[i], rp[i + 1], lo);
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

template <class V>
void spmv_dots_impl(const CsrView& a, const V* val, const double* x, double* y,
                    const DotPair* pr, std::size_t np, double* out) {
  const detail::RowPlan plan = detail::row_plan(a.row_ptr.data(), a.rows);
  detail::with_row_form(plan, [&](auto form) {
    spmv_dots_rows<decltype(form)::value>(a, val, x, y, pr, np, out, plan.lo);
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
