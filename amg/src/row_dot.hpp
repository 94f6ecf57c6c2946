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

// V: the type the values are read in (double, or float for the single-precision cycle).
// C: the type of the columns: index_t (x the vector itself), or std::int16_t, the columns as
// offsets from the row (row_offsets16, kcycle.hpp; x then points at the row's own entry): the
// same products in the same order, so the same sum bitwise, from 2 bytes a column.
template <bool Subtract, class V, class C>
inline double row_sum(double s, const V* val, const C* col, const double* x, offset_t begin,
                      offset_t end) {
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
