// Multicolour block Gauss-Seidel (see kcycle.hpp).
#include <algorithm>

#include "pamg/error.hpp"
#include "pamg/kcycle.hpp"
#include "parallel.hpp"

namespace pamg {

SmootherBlocks color_blocks(const CsrView& a, int block_rows) {
  if (block_rows < 1) throw Error("smoother: block_rows must be >= 1");
  SmootherBlocks sb;
  sb.block_rows = block_rows;
  const index_t n = a.rows;
  const index_t nb = (n + block_rows - 1) / block_rows;
  // Greedy colouring of the block graph, blocks in natural order: for a matrix in grid or
  // cell order the blocks form a chain and two colours suffice.
  std::vector<index_t> color(nb, -1), seen_by(nb + 1, -1);
  index_t ncolors = 0;
  std::vector<index_t> used;  // colours of the neighbours of the current block
  for (index_t blk = 0; blk < nb; ++blk) {
    used.clear();
    const index_t lo = blk * block_rows, hi = std::min(n, lo + block_rows);
    for (offset_t k = a.row_ptr[lo]; k < a.row_ptr[hi]; ++k) {
      // Most columns lie in the row's own block: test that first, without a division.
      if (a.col[k] >= lo && a.col[k] < hi) continue;
      const index_t other = a.col[k] / block_rows;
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
template <bool Forward, class V>
void sweep(const CsrView& a, const V* val, std::span<const double> inv_diag,
           std::span<const double> b, std::span<double> x, const SmootherBlocks& sb) {
  const index_t n = a.rows;
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  double* xp = x.data();
  // x_i += (b_i - sum_j a_ij x_j) / a_ii, with x_i itself still the old value in the sum.
  auto relax = [&](index_t i) {
    double s = b[i];
    for (offset_t k = rp[i]; k < rp[i + 1]; ++k) s -= static_cast<double>(val[k]) * xp[col[k]];
    xp[i] += s * inv_diag[i];
  };
  const index_t ncolors = static_cast<index_t>(sb.color_ptr.size()) - 1;
  for (index_t ci = 0; ci < ncolors; ++ci) {
    const index_t c = Forward ? ci : ncolors - 1 - ci;
    const index_t first = sb.color_ptr[c], last = sb.color_ptr[c + 1];
    // Blocks of one colour are not coupled: they may run at the same time.
#pragma omp parallel for schedule(static) if (last - first > 1 && n > detail::kParallelRows)
    for (index_t q = first; q < last; ++q) {
      const index_t qq = Forward ? q : last - 1 - (q - first);
      const index_t blk = sb.blocks[qq];
      const index_t lo = blk * sb.block_rows, hi = std::min(n, lo + sb.block_rows);
      if constexpr (Forward)
        for (index_t i = lo; i < hi; ++i) relax(i);
      else
        for (index_t i = hi - 1; i >= lo; --i) relax(i);
    }
  }
}

}  // namespace

void gauss_seidel_forward(const CsrView& a, std::span<const double> inv_diag,
                          std::span<const double> b, std::span<double> x,
                          const SmootherBlocks& blocks) {
  sweep<true>(a, a.val.data(), inv_diag, b, x, blocks);
}

void gauss_seidel_backward(const CsrView& a, std::span<const double> inv_diag,
                           std::span<const double> b, std::span<double> x,
                           const SmootherBlocks& blocks) {
  sweep<false>(a, a.val.data(), inv_diag, b, x, blocks);
}

void gauss_seidel_forward(const CsrView& a, std::span<const float> val32,
                          std::span<const double> inv_diag, std::span<const double> b,
                          std::span<double> x, const SmootherBlocks& blocks) {
  sweep<true>(a, val32.data(), inv_diag, b, x, blocks);
}

void gauss_seidel_backward(const CsrView& a, std::span<const float> val32,
                           std::span<const double> inv_diag, std::span<const double> b,
                           std::span<double> x, const SmootherBlocks& blocks) {
  sweep<false>(a, val32.data(), inv_diag, b, x, blocks);
}

}  // namespace pamg
