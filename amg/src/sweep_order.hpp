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

// A block's number by a multiplication instead of a division (Lemire, Kaser & Kurz 2019,
// "Faster remainder by direct computation": exact for every 32-bit dividend): a division costs
// tens of cycles, and restricted_upper() and first_sweep_ranges() took one or more per entry.
class BlockDivider {
 public:
  explicit BlockDivider(index_t br)
      : m_(br > 1 ? ~std::uint64_t{0} / static_cast<std::uint64_t>(br) + 1 : 0) {}
  index_t operator()(index_t j) const {
    if (m_ == 0) return j;  // blocks of one row
    __extension__ typedef unsigned __int128 wide;  // GCC and Clang
    return static_cast<index_t>((static_cast<wide>(m_) * static_cast<std::uint32_t>(j)) >> 64);
  }

 private:
  std::uint64_t m_;
};

class SweepOrder {
 public:
  explicit SweepOrder(const SmootherBlocks& sb)
      : br_(sb.block_rows), block_of_(sb.block_rows), rank_(sb.blocks.size()) {
    for (std::size_t q = 0; q < sb.blocks.size(); ++q)
      rank_[sb.blocks[q]] = static_cast<index_t>(q);
  }
  index_t block_rows() const { return br_; }
  index_t block_of(index_t j) const { return block_of_(j); }
  // Row i's block, found once per row: its first row and its place in the sweep.
  struct Row {
    index_t i, lo, rank;
  };
  Row row(index_t i) const {
    const index_t b = block_of_(i);
    return {i, b * br_, rank_[b]};
  }
  // Column j is relaxed after row r.i: later in its block, or in a block later in the sweep.
  // Most columns lie in the row's own block, tested first.
  bool later(const Row& r, index_t j) const {
    return static_cast<std::uint32_t>(j - r.lo) < static_cast<std::uint32_t>(br_)
               ? j > r.i
               : rank_[block_of_(j)] > r.rank;
  }
  bool later(index_t i, index_t j) const { return later(row(i), j); }

 private:
  index_t br_;
  BlockDivider block_of_;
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
