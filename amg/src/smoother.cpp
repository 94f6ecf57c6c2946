// Multicolour block Gauss-Seidel (see kcycle.hpp).
#include <algorithm>
#include <cstdint>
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
  std::vector<std::pair<index_t, index_t>> edges;  // (block, coupled block), both ways
  for (index_t blk = 0; blk < nb; ++blk) {
    const index_t lo = blk * block_rows, hi = std::min(n, lo + block_rows);
    index_t last = -1;
    for (offset_t k = a.row_ptr[lo]; k < a.row_ptr[hi]; ++k) {
      // Most columns lie in the row's own block: test that first, without a division.
      if (a.col[k] >= lo && a.col[k] < hi) continue;
      const index_t other = a.col[k] / block_rows;
      if (other == last) continue;
      last = other;
      edges.emplace_back(blk, other);
      edges.emplace_back(other, blk);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  // Greedy colouring of the block graph, blocks in natural order: for a matrix in grid or
  // cell order the blocks form a chain and two colours suffice.
  std::vector<index_t> color(nb, -1), seen_by(nb + 1, -1);
  index_t ncolors = 0;
  std::vector<index_t> used;  // colours of the neighbours of the current block
  std::size_t e = 0;
  for (index_t blk = 0; blk < nb; ++blk) {
    used.clear();
    for (; e < edges.size() && edges[e].first == blk; ++e) {
      const index_t other = edges[e].second;
      if (color[other] >= 0 && seen_by[color[other]] != blk) {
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
template <bool Forward, bool FromZero, class V>
void sweep(const CsrView& a, const V* val, std::span<const double> inv_diag,
           std::span<const double> b, std::span<double> x, const SmootherBlocks& sb,
           const std::uint32_t* ranges = nullptr) {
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
  // The full sweeps take two entries per trip of the loop (row_dot.hpp, bitwise the plain loop);
  // the first sweep's ranges (about half of a row) keep the plain loop, which measured faster on
  // the coarse levels' short ranges.
  auto relax = [&](index_t i) {
    double s = b[i];
    if constexpr (FromZero) {
      const offset_t first = rp[i] + ranges[2 * static_cast<std::size_t>(i)];
      const offset_t end = rp[i] + ranges[2 * static_cast<std::size_t>(i) + 1];
      for (offset_t k = first; k < end; ++k) s -= static_cast<double>(val[k]) * xp[col[k]];
    } else {
      s = detail::row_sum<true>(s, val, col, xp, rp[i], rp[i + 1]);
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

void gauss_seidel_forward(const CsrView& a, std::span<const float> val32,
                          std::span<const double> inv_diag, std::span<const double> b,
                          std::span<double> x, const SmootherBlocks& blocks) {
  sweep<true, false>(a, val32.data(), inv_diag, b, x, blocks);
}

void gauss_seidel_backward(const CsrView& a, std::span<const float> val32,
                           std::span<const double> inv_diag, std::span<const double> b,
                           std::span<double> x, const SmootherBlocks& blocks) {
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
    for (offset_t k = rp[i]; k < rp[i + 1]; ++k)
      if (col[k] != i && !order.later(i, col[k])) range.add(k);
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
  if (val32.empty())
    sweep<true, true>(a, a.val.data(), inv_diag, b, x, blocks, ranges.data());
  else
    sweep<true, true>(a, val32.data(), inv_diag, b, x, blocks, ranges.data());
}

}  // namespace pamg
