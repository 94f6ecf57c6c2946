#pragma once
// Private: the row-by-row pieces of level 0's values pass (galerkin_values.cpp) that both of its
// orders use: aggregate by aggregate (galerkin_values.cpp) and the fine rows in their natural
// order on a layout kept from the last step (galerkin_values_natural.cpp).
#include <cmath>
#include <cstdint>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/cycle_kernels.hpp"
#include "sweep_order.hpp"

namespace pamg::detail {

// The smoother's blocks as the fused pass reads them: each block's place in the forward sweep
// (restricted_upper()'s rank) and its colour. False when they are not blocks of `rows` rows
// without lines (a line sweep has no restricted upper part).
struct BlockOrder {
  index_t br = 0;
  std::vector<index_t> rank, color;
};

inline bool block_order(const SmootherBlocks& sb, index_t rows, BlockOrder& o) {
  const index_t br = sb.block_rows;
  if (br < 1 || sb.has_lines()) return false;
  const index_t nb = (rows + br - 1) / br;
  if (static_cast<index_t>(sb.blocks.size()) != nb || sb.color_ptr.size() < 2) return false;
  o.br = br;
  o.rank.assign(static_cast<std::size_t>(nb), 0);
  o.color.assign(static_cast<std::size_t>(nb), 0);
  for (index_t q = 0; q < nb; ++q) o.rank[sb.blocks[q]] = q;
  for (std::size_t c = 0; c + 1 < sb.color_ptr.size(); ++c)
    for (index_t q = sb.color_ptr[c]; q < sb.color_ptr[c + 1]; ++q)
      o.color[sb.blocks[q]] = static_cast<index_t>(c);
  return true;
}

// Whether entry (i, j) is relaxed after row i in the forward block sweep (restricted_upper()'s
// upper part): later in row i's own block [lo, lo + br), or a block of a later rank. A coupling to
// another block of row i's colour clears `colours` (raw arrays: the fused passes' hot loops).
inline bool relaxed_after(index_t i, index_t j, index_t lo, index_t br, index_t bi,
                          const index_t* rank, const index_t* color, bool& colours) {
  if (j >= lo && j - lo < br) return j > i;
  const index_t bj = j / br;
  colours &= color[bj] != color[bi];
  return rank[bj] > rank[bi];
}

// Row i couples no other block of its own colour.
// With ranges: row i's first sweep range (first_sweep_ranges) stored there too.
inline bool row_keeps_colours(const offset_t* rp, const index_t* col, index_t i,
                              const BlockOrder& o, std::uint32_t* ranges) {
  const index_t bi = i / o.br, lo = bi * o.br;
  bool ok = true;
  FirstRange range(rp[i]);
  for (offset_t k = rp[i]; k < rp[i + 1]; ++k) {
    const index_t j = col[k];
    const bool later = relaxed_after(i, j, lo, o.br, bi, o.rank.data(), o.color.data(), ok);
    if (j != i && !later) range.add(k);
  }
  if (ranges != nullptr) range.store(ranges, i);
  return ok;
}

// validate()'s checks of row i's columns (its pointers already checked: validate_pointers):
// in 0..cols-1 and increasing. Without branches: the rows are short and almost always valid.
inline bool columns_valid(const offset_t* rp, const index_t* col, index_t i, std::uint32_t cols) {
  const offset_t b = rp[i], e = rp[i + 1];
  if (b == e) return false;  // no diagonal
  int bad = 0;  // an int OR: a reduction the compiler vectorizes
  for (offset_t k = b + 1; k < e; ++k) bad |= col[k] <= col[k - 1];
  return bad == 0 && static_cast<std::uint32_t>(col[b]) < cols &&
         static_cast<std::uint32_t>(col[e - 1]) < cols;
}

// validate()'s checks of row i's entries (its pointers already checked: validate_pointers).
inline bool row_entries_valid(const CsrView& a, index_t i) {
  index_t prev = -1;
  bool ok = false;  // a positive diagonal seen
  for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
    const index_t j = a.col[k];
    const double v = a.val[k];
    if (j <= prev || j >= a.cols || !std::isfinite(v)) return false;
    ok |= j == i && v > 0;
    prev = j;
  }
  return ok;
}

}  // namespace pamg::detail
