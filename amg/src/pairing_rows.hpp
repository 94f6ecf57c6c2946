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

namespace pamg::detail {

struct RowScan {
  double diag = 0;        // a_ii (0 when the row has none)
  bool dominant = false;  // a_ii >= delta sum_{j != i} |a_ij| (rows without off-diagonals too)
  index_t crossing = 0;   // entries above the diagonal less those below (pattern of the row)
};

// The dominance sum sum_{j != i} |a_ij| in column order, as the test has always added it.
inline double off_diagonal_sum(const CsrView& a, index_t i) {
  double off = 0;
  for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
    if (a.col[k] != i) off += std::abs(a.val[k]);
  return off;
}

// Row i of a: the three at once. The sum of |a_ij| runs in two interleaved halves (one chain of
// dependent additions, 3 cycles an entry, was the loop's whole cost); when a_ii and delta times
// that sum are too close for its rounding to be ruled out, the test is redone with the sum in
// column order, so that the rows left out are exactly those of the column-order test.
inline RowScan scan_row(const CsrView& a, index_t i, double delta) {
  RowScan r;
  double off0 = 0, off1 = 0;
  index_t below = 0, above = 0;
  const offset_t begin = a.row_ptr[i], end = a.row_ptr[i + 1];
  offset_t k = begin;
  for (; k + 1 < end; k += 2) {
    const index_t j0 = a.col[k], j1 = a.col[k + 1];
    const double v0 = a.val[k], v1 = a.val[k + 1];
    r.diag += j0 == i ? v0 : 0.0;
    r.diag += j1 == i ? v1 : 0.0;
    off0 += j0 == i ? 0.0 : std::abs(v0);
    off1 += j1 == i ? 0.0 : std::abs(v1);
    below += (j0 < i) + (j1 < i);
    above += (j0 > i) + (j1 > i);
  }
  if (k < end) {
    const index_t j = a.col[k];
    r.diag += j == i ? a.val[k] : 0.0;
    off0 += j == i ? 0.0 : std::abs(a.val[k]);
    below += j < i;
    above += j > i;
  }
  r.crossing = above - below;
  // Either order of summation is within (entries - 1) 2^-53 of the exact sum, relative to the
  // sum of |a_ij|, and the product by delta rounds once more: past 4 (entries + 2) epsilons
  // the two orders cannot decide differently.
  const double bound = delta * (off0 + off1);
  const double margin =
      4.0 * static_cast<double>(end - begin + 2) * std::numeric_limits<double>::epsilon();
  if (std::abs(r.diag - bound) > margin * (std::abs(r.diag) + bound))
    r.dominant = r.diag >= bound;
  else
    r.dominant = r.diag >= delta * off_diagonal_sum(a, i);
  return r;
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

// The cuts of pairing_block_starts from step[r] = crossing_step(s, r) (the array is summed in
// place); 0 < block_rows < rows = step.size() (aggregation_pairing.cpp).
std::vector<index_t> starts_from_crossing(std::span<index_t> step, index_t block_rows);

}  // namespace pamg::detail
