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
  if (begin == end) return s;
  // The odd last entry without a branch: the rows' parities are mixed, so a branch on it
  // mispredicted about half the time (the seed's solve 1.36 -> 1.19 s, session 16). An even
  // row reads its last entry again and adds a signed zero in its place that leaves every s
  // bitwise as it was: s - (+0) and s + (-0) are s for every s, -0 and NaN included.
  const bool odd = k < end;
  const offset_t kt = odd ? k : end - 1;
  double p = static_cast<double>(val[kt]) * x[col[kt]];
  constexpr std::uint64_t kSign = std::uint64_t{1} << 63;
  const std::uint64_t keep = -static_cast<std::uint64_t>(odd);
  std::uint64_t bits;
  std::memcpy(&bits, &p, sizeof bits);
  bits = (bits & keep) | (Subtract ? 0 : kSign & ~keep);
  std::memcpy(&p, &bits, sizeof p);
  s = Subtract ? s - p : s + p;
  return s;
}

}  // namespace pamg::detail
