#pragma once
// The order in which a forward sweep of the multicolour block Gauss-Seidel (smoother.cpp)
// relaxes the rows: the colours in turn, the blocks of a colour in the order of sb.blocks (the
// order of the sweep on one thread; blocks of one colour are not coupled, so any order among
// them gives the same sweep), the rows of a block in increasing order. Shared by the fused
// restricted residual (cycle_kernels.cpp) and the first sweep's row ranges (smoother.cpp).
#include <cstdint>
#include <vector>

#include "pamg/kcycle.hpp"

namespace pamg::detail {

class SweepOrder {
 public:
  explicit SweepOrder(const SmootherBlocks& sb) : br_(sb.block_rows), rank_(sb.blocks.size()) {
    for (std::size_t q = 0; q < sb.blocks.size(); ++q)
      rank_[sb.blocks[q]] = static_cast<index_t>(q);
  }
  index_t block_rows() const { return br_; }
  // Column j is relaxed after row i: later in i's block, or in a block later in the sweep.
  // Most columns lie in the row's own block, tested first without a division.
  bool later(index_t i, index_t j) const {
    const index_t lo = i / br_ * br_;
    return j >= lo && j - lo < br_ ? j > i : rank_[j / br_] > rank_[i / br_];
  }

 private:
  index_t br_;
  std::vector<index_t> rank_;
};

// A row's range for the first forward sweep from zero (first_sweep_ranges, kcycle.hpp): from
// the first to the last of its entries whose column is relaxed before it, relative to the row's
// start; add() every entry in order, then store().
struct FirstRange {
  offset_t row_start, first, last;
  explicit FirstRange(offset_t start) : row_start(start), first(-1), last(start) {}
  void add(offset_t k) {  // entry k's column is relaxed before the row
    if (first < 0) first = k;
    last = k + 1;
  }
  void store(std::uint32_t* ranges, index_t i) const {
    ranges[2 * static_cast<std::size_t>(i)] =
        static_cast<std::uint32_t>(first < 0 ? 0 : first - row_start);
    ranges[2 * static_cast<std::size_t>(i) + 1] = static_cast<std::uint32_t>(last - row_start);
  }
};

}  // namespace pamg::detail
