// Multicolour block Gauss-Seidel (see kcycle.hpp).
#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "line_sweep.hpp"
#include "pamg/error.hpp"
#include "pamg/kcycle.hpp"
#include "parallel.hpp"
#include "row_dot.hpp"
#include "sweep_order.hpp"

namespace pamg {

SmootherBlocks color_blocks(const CsrView& a, int block_rows) {
  if (block_rows < 1) throw Error("smoother: block_rows must be >= 1");
  SmootherBlocks sb;
  sb.block_rows = block_rows;
  const index_t n = a.rows;
  const index_t nb = (n + block_rows - 1) / block_rows;
  // The block graph in both directions: a row of block p reading block q couples them even when
  // no row of q reads p (a pattern that is not symmetric: LSMPS, or rows left out of the
  // aggregation on coarse levels). Looking only at earlier blocks' columns would give such a
  // pair one colour: a race at 2 threads, and a sweep whose result depends on the order of the
  // blocks within a colour. For a symmetric pattern the graph is the one seen from either side.
  // First the blocks each block reads, without repeats (a mark per block; the sort of every
  // (block, other) pair it replaces was most of this function's 1.2-1.4 fine SpMV-equivalents
  // on the seed's level 0, session 13): blocks are independent, so in parallel.
  std::vector<std::vector<index_t>> reads(static_cast<std::size_t>(nb));
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const detail::BlockDivider block_of(block_rows);
#pragma omp parallel if (n > detail::kParallelRows)
  {
    std::vector<index_t> mark(static_cast<std::size_t>(nb), -1);
#pragma omp for schedule(dynamic, 4)
    for (index_t blk = 0; blk < nb; ++blk) {
      const index_t lo = blk * block_rows, width = std::min(n, lo + block_rows) - lo;
      std::vector<index_t>& out = reads[blk];
      // Most columns lie in the block's own rows: a branch-free test over a run of entries
      // first, the entries themselves only in runs that leave the block.
      constexpr offset_t kRun = 64;
      for (offset_t k0 = rp[lo]; k0 < rp[lo + width]; k0 += kRun) {
        const offset_t k1 = std::min(rp[lo + width], k0 + kRun);
        unsigned outside = 0;
        for (offset_t k = k0; k < k1; ++k)
          outside |= static_cast<std::uint32_t>(col[k] - lo) >= static_cast<std::uint32_t>(width);
        if (outside == 0) continue;
        for (offset_t k = k0; k < k1; ++k) {
          if (static_cast<std::uint32_t>(col[k] - lo) < static_cast<std::uint32_t>(width)) continue;
          const index_t other = block_of(col[k]);
          if (mark[other] == blk) continue;
          mark[other] = blk;
          out.push_back(other);
        }
      }
    }
  }
  // Each block's coupled blocks coloured before it (lower numbers), from either side; repeats
  // do not matter (the colours in use are gathered without them below).
  std::vector<std::vector<index_t>> earlier(static_cast<std::size_t>(nb));
  for (index_t blk = 0; blk < nb; ++blk)
    for (index_t other : reads[blk]) earlier[std::max(blk, other)].push_back(std::min(blk, other));
  // Greedy colouring of the block graph, blocks in natural order: for a matrix in grid or
  // cell order the blocks form a chain and two colours suffice.
  std::vector<index_t> color(nb, -1), seen_by(nb + 1, -1);
  index_t ncolors = 0;
  std::vector<index_t> used;  // colours of the neighbours of the current block
  for (index_t blk = 0; blk < nb; ++blk) {
    used.clear();
    for (index_t other : earlier[blk]) {
      if (seen_by[color[other]] != blk) {
        seen_by[color[other]] = blk;
        used.push_back(color[other]);
      }
    }
    std::sort(used.begin(), used.end());
    index_t c = 0;
    for (index_t u : used) {
      if (u != c) break;
      ++c;
    }
    color[blk] = c;
    ncolors = std::max(ncolors, c + 1);
  }
  sb.color_ptr.assign(static_cast<std::size_t>(ncolors) + 1, 0);
  for (index_t blk = 0; blk < nb; ++blk) ++sb.color_ptr[color[blk] + 1];
  for (index_t c = 0; c < ncolors; ++c) sb.color_ptr[c + 1] += sb.color_ptr[c];
  sb.blocks.resize(nb);
  std::vector<index_t> next(sb.color_ptr.begin(), sb.color_ptr.end() - 1);
  for (index_t blk = 0; blk < nb; ++blk) sb.blocks[next[color[blk]]++] = blk;
  return sb;
}

namespace {

// V: the type the matrix values are read in (double, or float for the single-precision
// cycle); the sums and x stay in double.
// FromZero: the first forward sweep from x = 0, reading only each row's range of entries whose
// columns hold a value by then (first_sweep_ranges); the entries left out multiply zeros, and
// subtracting a zero product leaves the sum bitwise as it was.
// Mixed: the rows' lengths of mixed parity (row_dot.hpp).
template <bool Forward, bool FromZero, bool Mixed, class V>
void sweep_rows(const CsrView& a, const V* val, std::span<const double> inv_diag,
                std::span<const double> b, std::span<double> x, const SmootherBlocks& sb,
                const std::uint32_t* ranges) {
  static_assert(Forward || !FromZero);
  if (sb.has_lines()) {
    detail::line_sweep(a, val, b, x, sb, Forward);
    return;
  }
  const index_t n = a.rows;
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  double* xp = x.data();
  // x_i += (b_i - sum_j a_ij x_j) / a_ii, with x_i itself still the old value in the sum.
  // The full sweeps take two entries per trip of the loop (row_dot.hpp, bitwise the plain loop).
  // The first sweep's ranges (about half of a row) keep the plain loop where the odd entry is a
  // branch (measured faster on the coarse levels' short ranges, session 13); with the rows'
  // parities mixed, the odd entry without a branch (Mixed) made the seed's solve ~2 % faster
  // there too (session 16).
  auto relax = [&](index_t i) {
    double s = b[i];
    if constexpr (FromZero) {
      const offset_t first = rp[i] + ranges[2 * static_cast<std::size_t>(i)];
      const offset_t end = rp[i] + ranges[2 * static_cast<std::size_t>(i) + 1];
      if constexpr (Mixed)
        s = detail::row_sum<true, true>(s, val, col, xp, first, end);
      else
        for (offset_t k = first; k < end; ++k) s -= static_cast<double>(val[k]) * xp[col[k]];
    } else {
      s = detail::row_sum<true, Mixed>(s, val, col, xp, rp[i], rp[i + 1]);
    }
    xp[i] += s * inv_diag[i];
  };
  // Rows of one block depend on each other through x, so a sweep over one block runs at the
  // latency of each row's sum (measured: half the bandwidth of the SpMV). Blocks of one colour
  // are not coupled, so two of them are swept together, a row of each in turn: two independent
  // dependence chains for the processor to overlap, and bitwise the same sweep (each row reads
  // exactly the values it read before).
  auto sweep_pair = [&](index_t blk_a, index_t blk_b) {
    const index_t lo_a = blk_a * sb.block_rows, hi_a = std::min(n, lo_a + sb.block_rows);
    const index_t lo_b = blk_b * sb.block_rows, hi_b = std::min(n, lo_b + sb.block_rows);
    const index_t both = std::min(hi_a - lo_a, hi_b - lo_b);
    if constexpr (Forward) {
      for (index_t t = 0; t < both; ++t) {
        relax(lo_a + t);
        relax(lo_b + t);
      }
      for (index_t i = lo_a + both; i < hi_a; ++i) relax(i);
      for (index_t i = lo_b + both; i < hi_b; ++i) relax(i);
    } else {
      for (index_t t = 1; t <= both; ++t) {
        relax(hi_a - t);
        relax(hi_b - t);
      }
      for (index_t i = hi_a - both - 1; i >= lo_a; --i) relax(i);
      for (index_t i = hi_b - both - 1; i >= lo_b; --i) relax(i);
    }
  };
  auto sweep_one = [&](index_t blk) {
    const index_t lo = blk * sb.block_rows, hi = std::min(n, lo + sb.block_rows);
    if constexpr (Forward)
      for (index_t i = lo; i < hi; ++i) relax(i);
    else
      for (index_t i = hi - 1; i >= lo; --i) relax(i);
  };
  const index_t ncolors = static_cast<index_t>(sb.color_ptr.size()) - 1;
  for (index_t ci = 0; ci < ncolors; ++ci) {
    const index_t c = Forward ? ci : ncolors - 1 - ci;
    const index_t first = sb.color_ptr[c], count = sb.color_ptr[c + 1] - first;
    const index_t pairs = count / 2;
    // Blocks of one colour are not coupled: they may run at the same time, in any order.
#pragma omp parallel for schedule(static) if (pairs > 1 && n > detail::kParallelRows)
    for (index_t q = 0; q < pairs; ++q)
      sweep_pair(sb.blocks[first + 2 * q], sb.blocks[first + 2 * q + 1]);
    if (count % 2 == 1) sweep_one(sb.blocks[first + count - 1]);
  }
}

template <bool Forward, bool FromZero, class V>
void sweep(const CsrView& a, const V* val, std::span<const double> inv_diag,
           std::span<const double> b, std::span<double> x, const SmootherBlocks& sb,
           const std::uint32_t* ranges = nullptr) {
  auto range_length = [ranges](index_t i) {
    const std::size_t q = 2 * static_cast<std::size_t>(i);
    return ranges[q + 1] - ranges[q];
  };
  const bool mixed = FromZero ? detail::mixed_parities(a.rows, range_length)
                              : detail::mixed_parities(a.row_ptr.data(), a.rows);
  if (mixed)
    sweep_rows<Forward, FromZero, true>(a, val, inv_diag, b, x, sb, ranges);
  else
    sweep_rows<Forward, FromZero, false>(a, val, inv_diag, b, x, sb, ranges);
}

}  // namespace

void gauss_seidel_forward(const CsrView& a, std::span<const double> inv_diag,
                          std::span<const double> b, std::span<double> x,
                          const SmootherBlocks& blocks) {
  sweep<true, false>(a, a.val.data(), inv_diag, b, x, blocks);
}

void gauss_seidel_backward(const CsrView& a, std::span<const double> inv_diag,
                           std::span<const double> b, std::span<double> x,
                           const SmootherBlocks& blocks) {
  sweep<false, false>(a, a.val.data(), inv_diag, b, x, blocks);
}

namespace {
// val32 empty: a's double values (the float overloads read through a null pointer before
// session 14); else one value per entry of a.
void check_values(const CsrView& a, std::span<const float> val32, const char* who) {
  if (!val32.empty() && val32.size() != static_cast<std::size_t>(a.nnz()))
    throw Error(std::string(who) + ": " + std::to_string(val32.size()) +
                " single-precision values for a matrix of " + std::to_string(a.nnz()) +
                " entries");
}
}  // namespace

void gauss_seidel_forward(const CsrView& a, std::span<const float> val32,
                          std::span<const double> inv_diag, std::span<const double> b,
                          std::span<double> x, const SmootherBlocks& blocks) {
  check_values(a, val32, "gauss_seidel_forward");
  if (val32.empty())
    sweep<true, false>(a, a.val.data(), inv_diag, b, x, blocks);
  else
    sweep<true, false>(a, val32.data(), inv_diag, b, x, blocks);
}

void gauss_seidel_backward(const CsrView& a, std::span<const float> val32,
                           std::span<const double> inv_diag, std::span<const double> b,
                           std::span<double> x, const SmootherBlocks& blocks) {
  check_values(a, val32, "gauss_seidel_backward");
  if (val32.empty())
    sweep<false, false>(a, a.val.data(), inv_diag, b, x, blocks);
  else
    sweep<false, false>(a, val32.data(), inv_diag, b, x, blocks);
}

detail::HugeVector<std::uint32_t> first_sweep_ranges(const CsrView& a, const SmootherBlocks& sb) {
  detail::HugeVector<std::uint32_t> out;
  if (sb.has_lines() || sb.block_rows < 1) return out;
  const detail::SweepOrder order(sb);
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  out.resize(2 * static_cast<std::size_t>(a.rows));
  std::uint32_t* r = out.data();
#pragma omp parallel for schedule(static) if (a.rows > detail::kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) {
    // The diagonal multiplies x_i = 0: left out like the later entries.
    detail::FirstRange range(rp[i]);
    const detail::SweepOrder::Row row = order.row(i);
    for (offset_t k = rp[i]; k < rp[i + 1]; ++k)
      if (col[k] != i && !order.later(row, col[k])) range.add(k);
    range.store(r, i);
  }
  return out;
}

void gauss_seidel_forward_from_zero(const CsrView& a, std::span<const float> val32,
                                    std::span<const double> inv_diag, std::span<const double> b,
                                    std::span<double> x, const SmootherBlocks& blocks,
                                    std::span<const std::uint32_t> ranges) {
  if (ranges.size() != 2 * static_cast<std::size_t>(a.rows))
    throw Error("gauss_seidel_forward_from_zero: the row ranges do not match the matrix");
  check_values(a, val32, "gauss_seidel_forward_from_zero");
  if (val32.empty())
    sweep<true, true>(a, a.val.data(), inv_diag, b, x, blocks, ranges.data());
  else
    sweep<true, true>(a, val32.data(), inv_diag, b, x, blocks, ranges.data());
}

}  // namespace pamg
