// The symmetric part that the pairing works on, and the composition of two pairings' aggregates
// (pamg/aggregation.hpp). The pairing is in aggregation_pairing.cpp, Galerkin in galerkin.cpp.
#include "pamg/aggregation.hpp"

#include "large_arrays.hpp"
#include "parallel.hpp"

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

std::uint64_t aggregates_hash(const Aggregates& a) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::int64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= static_cast<std::uint64_t>(v >> (8 * b)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  for (index_t c : a.aggregate) mix(c);
  mix(a.count);
  return h;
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

}  // namespace pamg
