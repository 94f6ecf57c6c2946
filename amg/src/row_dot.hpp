#pragma once
// One CSR row's sum s +/- sum_k val[k] x[col[k]], the entries taken in order in one running sum
// (bitwise the plain loop `for k: s -= val[k] * x[col[k]]`), two entries per trip of the loop:
// the K-cycle's sweeps (smoother.cpp), its products (cycle_kernels.cpp) and FCG's A z. Session 13
// measured on the seed (docs/history/solver-log.md, "Session 13: the row sums' dependence
// chains"): the kernels are bound by the instructions around each entry, not by the chain of
// additions -- partial sums (2 or 4) bought no more than this unrolling of the one chain, and
// an AVX2 version with gathers was 10-45 % slower on this processor.
#include <cstdint>
#include <cstring>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "pamg/csr.hpp"

namespace pamg::detail {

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
  // row reads its last entry again and adds a signed zero in its place that leaves every s
  // bitwise as it was: s - (+0) and s + (-0) are s for every s, -0 and NaN included.
  const bool odd = k < end;
  const offset_t kt = odd ? k : end - 1;
  const double p = static_cast<double>(val[kt]) * x[col[kt]];
  const std::uint64_t keep = -static_cast<std::uint64_t>(odd);
#ifdef __SSE2__
  // The mask applied in the vector registers: the product does not leave them (a move to the
  // integer registers and back would lengthen the sweeps' chain through the last x_j).
  const __m128d m = _mm_castsi128_pd(_mm_cvtsi64_si128(static_cast<long long>(keep)));
  __m128d pv = _mm_and_pd(_mm_set_sd(p), m);
  if constexpr (!Subtract) pv = _mm_or_pd(pv, _mm_andnot_pd(m, _mm_set_sd(-0.0)));
  const double t = _mm_cvtsd_f64(pv);
#else
  constexpr std::uint64_t kSign = std::uint64_t{1} << 63;
  std::uint64_t bits;
  std::memcpy(&bits, &p, sizeof bits);
  bits = (bits & keep) | (Subtract ? 0 : kSign & ~keep);
  double t;
  std::memcpy(&t, &bits, sizeof t);
#endif
  s = Subtract ? s - t : s + t;
  return s;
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

}  // namespace pamg::detail
