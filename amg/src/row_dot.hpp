#pragma once
// One CSR row's sum s +/- sum_k val[k] x[col[k]], the entries taken in order in one running sum
// (bitwise the plain loop `for k: s -= val[k] * x[col[k]]`), two entries per trip of the loop:
// the K-cycle's full sweeps (smoother.cpp) and its products (cycle_kernels.cpp). Session 13
// measured on the seed (docs/history/solver-log.md, "Session 13: the row sums' dependence
// chains"): the kernels are bound by the instructions around each entry, not by the chain of
// additions -- partial sums (2 or 4) bought no more than this unrolling of the one chain, and
// an AVX2 version with gathers was 10-45 % slower on this processor.
#include "pamg/csr.hpp"

namespace pamg::detail {

// V: the type the values are read in (double, or float for the single-precision cycle); C:
// the columns' (std::int16_t for the compact restricted upper parts, x then offset by a base).
template <bool Subtract, class V, class C = index_t>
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
  if (k < end) {
    const double p = static_cast<double>(val[k]) * x[col[k]];
    s = Subtract ? s - p : s + p;
  }
  return s;
}

}  // namespace pamg::detail
