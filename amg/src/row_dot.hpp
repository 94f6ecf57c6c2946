#pragma once
// One CSR row's sum s +/- sum_k val[k] x[col[k]], the entries taken in order in one running sum
// (bitwise the plain loop `for k: s -= val[k] * x[col[k]]`), two entries per trip of the loop:
// the K-cycle's sweeps (smoother.cpp), its products (cycle_kernels.cpp) and FCG's A z. Session 13
// measured on the seed (docs/history/solver-log.md, "Session 13: the row sums' dependence
// chains"): the kernels are bound by the instructions around each entry, not by the chain of
// additions -- partial sums (2 or 4) bought no more than this unrolling of the one chain, and
// an AVX2 version with gathers was 10-45 % slower on this processor.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "pamg/csr.hpp"

namespace pamg::detail {

// A product kept, or replaced by the signed zero that leaves a sum bitwise as it was:
// s - (+0) and s + (-0) are s for every s, -0, infinities and NaN included.
template <bool Subtract>
inline double masked_term(double p, bool keep_it) {
  const std::uint64_t keep = -static_cast<std::uint64_t>(keep_it);
#ifdef __SSE2__
  // The mask applied in the vector registers: the product does not leave them (a move to the
  // integer registers and back would lengthen the sweeps' chain through the last x_j).
  const __m128d m = _mm_castsi128_pd(_mm_cvtsi64_si128(static_cast<long long>(keep)));
  __m128d pv = _mm_and_pd(_mm_set_sd(p), m);
  if constexpr (!Subtract) pv = _mm_or_pd(pv, _mm_andnot_pd(m, _mm_set_sd(-0.0)));
  return _mm_cvtsd_f64(pv);
#else
  constexpr std::uint64_t kSign = std::uint64_t{1} << 63;
  std::uint64_t bits;
  std::memcpy(&bits, &p, sizeof bits);
  bits = (bits & keep) | (Subtract ? 0 : kSign & ~keep);
  double t;
  std::memcpy(&t, &bits, sizeof t);
  return t;
#endif
}

// V: the type the values are read in (double, or float for the single-precision cycle); C:
// the columns' (std::int16_t for the compact restricted upper parts, x then offset by a base).
// MixedParity: the odd last entry without a branch (mixed_parities below decides).
template <bool Subtract, bool MixedParity = false, class V, class C = index_t>
inline double row_sum(double s, const V* val, const C* col, const double* x,
                      offset_t begin, offset_t end) {
  offset_t k = begin;
  for (; k + 2 <= end; k += 2) {
    const double p0 = static_cast<double>(val[k]) * x[col[k]];
    const double p1 = static_cast<double>(val[k + 1]) * x[col[k + 1]];
    if constexpr (Subtract) {
      s -= p0;
      s -= p1;
    } else {
      s += p0;
      s += p1;
    }
  }
  if constexpr (!MixedParity) {
    if (k < end) {
      const double p = static_cast<double>(val[k]) * x[col[k]];
      s = Subtract ? s - p : s + p;
    }
    return s;
  }
  if (begin == end) return s;
  // The odd last entry without a branch: where the rows' parities are mixed, a branch on it
  // mispredicts about half the time (the seed's solve 1.36 -> 1.19 s, session 16). An even
  // row reads its last entry again and adds a signed zero in its place (masked_term).
  const bool odd = k < end;
  const offset_t kt = odd ? k : end - 1;
  const double t = masked_term<Subtract>(static_cast<double>(val[kt]) * x[col[kt]], odd);
  return Subtract ? s - t : s + t;
}

// Whether a matrix's rows (count(i): row i's entries in the sum) mix odd and even lengths, from
// 64 rows spread evenly: then row_sum<..., true> (no branch on the odd entry) pays. Where one
// parity dominates (5- and 7-point stencils: all odd but the boundary), the branch is predicted
// and its masked form measured 7-10 % slower (the 10^5 suite's Poisson, convection-diffusion and
// jump families, session 16). Either form gives the same sums, bit for bit.
template <class Count>
bool mixed_parities(index_t rows, Count count) {
  constexpr index_t kSamples = 64;
  const index_t n = rows < kSamples ? rows : kSamples;
  index_t odd = 0;
  for (index_t t = 0; t < n; ++t)
    odd += count(static_cast<index_t>(static_cast<std::int64_t>(t) * rows / n)) & 1;
  return 8 * odd >= n && 8 * odd <= 7 * n && n > 0;
}

// The same for a CSR pattern's rows.
inline bool mixed_parities(const offset_t* row_ptr, index_t rows) {
  return mixed_parities(rows, [row_ptr](index_t i) { return row_ptr[i + 1] - row_ptr[i]; });
}

// How a kernel ends its rows, chosen per call from a sample of them (row_plan): kBranch, the
// loop and a branch on the odd entry; kParity, the odd entry masked (the parities mixed);
// kWindow, a fixed trip count for rows of lo .. lo + kWindowSlots entries (the trip counts
// mixed: the loop's own exit mispredicts), the others as kParity; products only (see
// row_sum_window). All three give the same bits.
enum class RowForm { kBranch, kParity, kWindow };

struct RowPlan {
  RowForm form = RowForm::kBranch;
  offset_t lo = 0;  // kWindow: the entries every row of the window holds, >= 1
};

inline constexpr offset_t kWindowSlots = 4;

// A row of lo .. lo + Slots entries: lo entries in pairs (the same trips for every row, so the
// loop's exit is predicted), then Slots more entries without a branch, the ones past the row's
// end read as its last entry again, and the sum after each slot kept in a small array; the row's
// own sum is the one its length picks, the plain chain's bit for bit. The pick is a load the
// processor forwards from that slot's store, so the slots past the end stay off the path to the
// result. Measured on the seed's level 0 (window_micro.cpp, session 16), y = A x in float values:
// 9.3 ms with the odd entry masked (kParity), 8.2 with the slots past the end masked to a signed
// zero, 7.4 picked. Products only: rows that are independent. A Gauss-Seidel sweep's rows are
// one chain through x, and there both fixed forms were slower than kParity (10.6 against 13.1
// masked and 14.2 picked): the slots' latency lands on the chain.
template <bool Subtract, offset_t Slots = kWindowSlots, class V, class C>
inline double row_sum_window(double s, const V* val, const C* col, const double* x,
                             offset_t begin, offset_t end, offset_t lo) {
  using U = std::make_unsigned_t<offset_t>;
  const offset_t rem = end - begin - lo;
  if (static_cast<U>(rem) > static_cast<U>(Slots)) [[unlikely]]
    return row_sum<Subtract, true>(s, val, col, x, begin, end);
  // lo entries: row_sum's loop of pairs and its branch on an odd lo, taken alike by every row.
  s = row_sum<Subtract>(s, val, col, x, begin, begin + lo);
  offset_t k = begin + lo;
  // volatile: the sums must go through memory (a chain of selects would wait for every slot).
  volatile double sums[Slots + 1];
  sums[0] = s;
  const offset_t last = end - 1;
  for (offset_t j = 0; j < Slots; ++j, ++k) {
    const offset_t kt = k < end ? k : last;
    const double p = static_cast<double>(val[kt]) * x[col[kt]];
    s = Subtract ? s - p : s + p;
    sums[j + 1] = s;
  }
  return sums[rem];
}

// row_sum in the plan's form (lo: RowPlan::lo).
template <bool Subtract, RowForm Form, class V, class C>
inline double row_sum_as(double s, const V* val, const C* col, const double* x, offset_t begin,
                         offset_t end, offset_t lo) {
  if constexpr (Form == RowForm::kWindow)
    return row_sum_window<Subtract>(s, val, col, x, begin, end, lo);
  else
    return row_sum<Subtract, Form == RowForm::kParity>(s, val, col, x, begin, end);
}

// The plan from 64 rows spread evenly (count(i): row i's entries in the sum). kWindow where
// 7/8 of them fit one window but no trip count of the pairs' loop holds 7/8 of them (the seed's
// level 0: 11-16 entries, trips of 5-8); else kParity where the parities are mixed. Levels of
// fewer than kWindowRows rows keep the parity rule: the K-cycle calls their kernels most often,
// and their time is too short to pay for sorting the sample.
inline constexpr index_t kWindowRows = 4096;

template <offset_t Slots = kWindowSlots, class Count>
RowPlan row_plan(index_t rows, Count count) {
  const RowPlan parity{mixed_parities(rows, count) ? RowForm::kParity : RowForm::kBranch, 0};
  if (rows < kWindowRows) return parity;
  // 64 rows at the golden ratio's multiples: the evenly spread sample of mixed_parities falls on
  // a grid's boundary column every 8th row of the seed (1000 x 1000 particles: 9 of 64 rows of
  // 6-10 entries, 0.7 % of all).
  constexpr index_t n = 64;
  offset_t len[n];
  for (index_t t = 0; t < n; ++t) {
    const std::uint64_t frac = (static_cast<std::uint64_t>(t) * 0x9E3779B97F4A7C15ull) >> 32;
    len[t] = count(static_cast<index_t>((frac * static_cast<std::uint64_t>(rows)) >> 32));
  }
  std::sort(len, len + n);
  index_t best = 0, trips_mode = 0, run = 0;
  offset_t lo = 0;
  for (index_t a = 0, b = 0; a < n; ++a) {
    while (b < n && len[b] <= len[a] + Slots) ++b;
    if (b - a > best) best = b - a, lo = len[a];
    run = a > 0 && len[a] / 2 == len[a - 1] / 2 ? run + 1 : 1;  // sorted: equal trips adjacent
    trips_mode = run > trips_mode ? run : trips_mode;
  }
  if (lo >= 1 && 8 * best >= 7 * n && 8 * trips_mode < 7 * n) return {RowForm::kWindow, lo};
  return parity;
}

inline RowPlan row_plan(const offset_t* row_ptr, index_t rows) {
  return row_plan(rows, [row_ptr](index_t i) { return row_ptr[i + 1] - row_ptr[i]; });
}

// f(std::integral_constant<RowForm, plan.form>{}): one kernel instance per form.
template <class F>
void with_row_form(const RowPlan& plan, F&& f) {
  switch (plan.form) {
    case RowForm::kWindow: f(std::integral_constant<RowForm, RowForm::kWindow>{}); break;
    case RowForm::kParity: f(std::integral_constant<RowForm, RowForm::kParity>{}); break;
    case RowForm::kBranch: f(std::integral_constant<RowForm, RowForm::kBranch>{}); break;
  }
}

}  // namespace pamg::detail
