// color_blocks() (smoother.cpp) against the colouring from its definition, written as it was
// before session 13: every (block, coupled block) pair in both directions, sorted and made unique,
// then the greedy colouring of the blocks in natural order. The new one marks each block's coupled
// blocks instead of sorting the pairs, and scans the blocks in parallel; the colours and the order
// of the blocks must be the same, at one thread and two.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "pamg/kcycle.hpp"

namespace {

using pamg::index_t;
using pamg::offset_t;

pamg::SmootherBlocks reference_colouring(const pamg::CsrMatrix& a, index_t br) {
  const index_t n = a.rows, nb = (n + br - 1) / br;
  std::vector<std::pair<index_t, index_t>> edges;
  for (index_t i = 0; i < n; ++i)
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] / br != i / br) {
        edges.emplace_back(i / br, a.col[k] / br);
        edges.emplace_back(a.col[k] / br, i / br);
      }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<index_t> color(nb, -1);
  index_t ncolors = 0;
  for (index_t blk = 0; blk < nb; ++blk) {
    std::vector<char> used(nb + 1, 0);
    for (const auto& [p, q] : edges)
      if (p == blk && q < blk) used[color[q]] = 1;
    index_t c = 0;
    while (used[c]) ++c;
    color[blk] = c;
    ncolors = std::max(ncolors, c + 1);
  }
  pamg::SmootherBlocks sb;
  sb.block_rows = br;
  sb.color_ptr.assign(ncolors + 1, 0);
  for (index_t c = 0; c < ncolors; ++c)
    for (index_t blk = 0; blk < nb; ++blk)
      if (color[blk] == c) sb.blocks.push_back(blk);
  for (index_t blk = 0; blk < nb; ++blk) ++sb.color_ptr[color[blk] + 1];
  for (index_t c = 0; c < ncolors; ++c) sb.color_ptr[c + 1] += sb.color_ptr[c];
  return sb;
}

// Rows coupled to nearby rows and, in some rows, to far ones; one_way: the far couplings are not
// mirrored (an unsymmetric pattern, as LSMPS or rows left out of the aggregation), and some rows
// are stored unsorted.
pamg::CsrMatrix coupled_rows(index_t n, unsigned seed, bool one_way) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<index_t> far(0, n - 1);
  std::vector<std::vector<index_t>> rows(n);
  for (index_t i = 0; i < n; ++i) {
    rows[i].push_back(i);
    for (index_t d : {-2, -1, 1, 2})
      if (i + d >= 0 && i + d < n) rows[i].push_back(i + d);
    if (rng() % 97 == 0) {
      const index_t j = far(rng);
      rows[i].push_back(j);
      if (!one_way) rows[j].push_back(i);
    }
  }
  pamg::CsrMatrix a;
  a.rows = a.cols = n;
  for (index_t i = 0; i < n; ++i) {
    std::sort(rows[i].begin(), rows[i].end());
    rows[i].erase(std::unique(rows[i].begin(), rows[i].end()), rows[i].end());
    if (one_way && i % 5 == 0) std::reverse(rows[i].begin(), rows[i].end());
    for (index_t j : rows[i]) {
      a.col.push_back(j);
      a.val.push_back(j == i ? 4.0 : -1.0);
    }
    a.row_ptr.push_back(static_cast<offset_t>(a.col.size()));
  }
  return a;
}

}  // namespace

TEST(BlockColouring, IsTheGreedyColouringOfTheBlockGraph) {
  const int threads = omp_get_max_threads();
  int cases = 0, most_colours = 0;
  for (bool one_way : {false, true})
    for (const auto& [n, br] : {std::pair<index_t, index_t>{3000, 1}, {3000, 7}, {3000, 64},
                                {3000, 5000}, {60000, 600}, {60001, 16384}}) {
      const pamg::CsrMatrix a = coupled_rows(n, 11 + static_cast<unsigned>(br), one_way);
      const pamg::SmootherBlocks ref = reference_colouring(a, br);
      for (int t : {1, 2}) {
        omp_set_num_threads(t);
        const pamg::SmootherBlocks sb = pamg::color_blocks(a.view(), br);
        EXPECT_EQ(sb.color_ptr, ref.color_ptr) << n << " rows, blocks of " << br << ", " << t;
        EXPECT_EQ(sb.blocks, ref.blocks) << n << " rows, blocks of " << br << ", " << t;
        most_colours = std::max(most_colours, static_cast<int>(sb.color_ptr.size()) - 1);
        ++cases;
      }
    }
  omp_set_num_threads(threads);
  EXPECT_EQ(cases, 24);
  EXPECT_GE(most_colours, 4);  // not only the chain's two colours: the far couplings count
}
