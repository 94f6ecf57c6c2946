#pragma once
// The per-row scan both pairings start with (plain: aggregation_pairing.cpp, quality:
// quality_aggregation.cpp): the diagonal, the dominance test that leaves a row out of
// aggregation, and the row's step of the crossing counts that place the block cuts
// (pairing_block_starts). One pass over the row for the three (each was a pass over the matrix
// of its own: about one fine SpMV each on the seed's 10^6 matrix).
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "pamg/csr.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pamg::detail {

struct RowScan {
  double diag = 0;        // a_ii (0 when the row has none)
  bool dominant = false;  // a_ii >= delta sum_{j != i} |a_ij| (rows without off-diagonals too)
  index_t crossing = 0;   // entries above the diagonal less those below (pattern of the row)
  index_t above = 0;      // entries above the diagonal (j > i)
  double sum = 0;         // sum_j a_ij in column order (symmetric_row_sums), when asked for
};

// Row i (entries [begin, end) of col, val): the diagonal, the crossing step, with Dominance the
// test and with Sum the row sum. Four entries a step in SSE2 masks: the diagonal and the counts
// need no branch on j == i (GCC made the former ternaries branches, mispredicted once a row,
// and the scan cost 2 ns an entry, twice a fine SpMV, session 16). The diagonal is the one
// masked value plus zeros: exact. The sum of |a_ij| runs in four lanes; when a_ii and delta
// times that sum are too close for its rounding to be ruled out, the test is redone with the sum
// in column order, so that the rows left out are exactly those of the column-order test. The
// row sum is one chain in column order: symmetric_row_sums' value bitwise.
template <bool Dominance, bool Sum>
inline RowScan scan_row_entries(const index_t* col, const double* val, offset_t begin,
                                offset_t end, index_t i, double delta) {
  RowScan r;
  offset_t k = begin;
  double off = 0;
  index_t below = 0, above = 0;
#if defined(__SSE2__)
  const __m128i vi = _mm_set1_epi32(i);
  const __m128d magnitude = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  __m128d diag2 = _mm_setzero_pd(), off01 = _mm_setzero_pd(), off23 = _mm_setzero_pd();
  __m128i below4 = _mm_setzero_si128(), above4 = _mm_setzero_si128();
  for (; k + 3 < end; k += 4) {
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(col + k));
    const __m128i eq = _mm_cmpeq_epi32(c, vi);
    below4 = _mm_sub_epi32(below4, _mm_cmplt_epi32(c, vi));
    above4 = _mm_sub_epi32(above4, _mm_cmpgt_epi32(c, vi));
    const __m128d eq01 = _mm_castsi128_pd(_mm_unpacklo_epi32(eq, eq));
    const __m128d eq23 = _mm_castsi128_pd(_mm_unpackhi_epi32(eq, eq));
    const __m128d v01 = _mm_loadu_pd(val + k), v23 = _mm_loadu_pd(val + k + 2);
    diag2 = _mm_add_pd(diag2, _mm_and_pd(eq01, v01));
    diag2 = _mm_add_pd(diag2, _mm_and_pd(eq23, v23));
    if constexpr (Dominance) {
      off01 = _mm_add_pd(off01, _mm_andnot_pd(eq01, _mm_and_pd(magnitude, v01)));
      off23 = _mm_add_pd(off23, _mm_andnot_pd(eq23, _mm_and_pd(magnitude, v23)));
    }
    if constexpr (Sum) r.sum = (((r.sum + val[k]) + val[k + 1]) + val[k + 2]) + val[k + 3];
  }
  alignas(16) index_t counts[4], above_counts[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(counts), _mm_sub_epi32(above4, below4));
  _mm_store_si128(reinterpret_cast<__m128i*>(above_counts), above4);
  r.crossing = counts[0] + counts[1] + counts[2] + counts[3];
  r.above = above_counts[0] + above_counts[1] + above_counts[2] + above_counts[3];
  r.diag = _mm_cvtsd_f64(diag2) + _mm_cvtsd_f64(_mm_unpackhi_pd(diag2, diag2));
  if constexpr (Dominance) {
    const __m128d o = _mm_add_pd(off01, off23);
    off = _mm_cvtsd_f64(o) + _mm_cvtsd_f64(_mm_unpackhi_pd(o, o));
  }
#endif
  for (; k < end; ++k) {
    const index_t j = col[k];
    const double v = val[k];
    r.diag += j == i ? v : 0.0;
    if constexpr (Dominance) off += j == i ? 0.0 : std::abs(v);
    if constexpr (Sum) r.sum += v;
    below += j < i;
    above += j > i;
  }
  r.crossing += above - below;
  r.above += above;
  if constexpr (Dominance) {
    // Any order of summation is within (entries - 1) 2^-53 of the exact sum, relative to the
    // sum of |a_ij|, and the product by delta rounds once more: past 4 (entries + 2) epsilons
    // two orders cannot decide differently.
    const double bound = delta * off;
    const double margin =
        4.0 * static_cast<double>(end - begin + 2) * std::numeric_limits<double>::epsilon();
    if (std::abs(r.diag - bound) > margin * (std::abs(r.diag) + bound)) {
      r.dominant = r.diag >= bound;
    } else {
      double column_order = 0;
      for (offset_t q = begin; q < end; ++q)
        if (col[q] != i) column_order += std::abs(val[q]);
      r.dominant = r.diag >= delta * column_order;
    }
  }
  return r;
}

// Row i of a: the diagonal, the dominance test and the crossing step at once.
inline RowScan scan_row(const CsrView& a, index_t i, double delta) {
  return scan_row_entries<true, false>(a.col.data(), a.val.data(), a.row_ptr[i],
                                       a.row_ptr[i + 1], i, delta);
}

// crossing(r) = entries (i, j) with i < r <= j; with a symmetric pattern it grows from r to
// r + 1 by the entries above the diagonal in row r less those below it (RowScan::crossing).
inline index_t crossing_step(const CsrView& s, index_t r) {
  index_t below = 0, above = 0;
  for (offset_t k = s.row_ptr[r]; k < s.row_ptr[r + 1]; ++k) {
    below += s.col[k] < r;
    above += s.col[k] > r;
  }
  return above - below;
}

// The entries of row r of s not above the diagonal (j <= r): those before the first j > r, the
// rows being sorted (a well-formed CSR matrix, csr.hpp).
inline index_t entries_not_above(const CsrView& s, index_t r) {
  index_t count = 0;
  for (offset_t k = s.row_ptr[r]; k < s.row_ptr[r + 1]; ++k) count += s.col[k] <= r;
  return count;
}

// The cuts of pairing_block_starts from step[r] = crossing_step(s, r) (the array is summed in
// place); 0 < block_rows < rows = step.size() (aggregation_pairing.cpp).
std::vector<index_t> starts_from_crossing(std::span<index_t> step, index_t block_rows);

}  // namespace pamg::detail
