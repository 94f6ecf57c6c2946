#pragma once
// Pairing in row blocks (the parallel variants). The blocks are set by the matrix and
// AggregationParams::block_rows, never by the thread count, so the aggregates are the same at
// any number of threads. Each block numbers its aggregates from 0 and stores its count in
// counts[b + 1]; number_block_aggregates turns the per-block numbers into one numbering.
#include <cstddef>
#include <vector>

#include "pamg/aggregation.hpp"

namespace pamg::detail {

// starts[b] .. starts[b + 1]: the rows of block b (pairing_block_starts). One thread: an
// addition per row (0.3-0.7 ms for the seed's 10^6 rows), where a parallel region of its own
// cost a scheduler time slice whenever the other thread had been descheduled (25-35 ms at load
// 15, session 13's probe: more than the whole pass's serial part).
inline void number_block_aggregates(std::vector<index_t>& counts,
                                    const std::vector<index_t>& starts, Aggregates& out) {
  const auto nblocks = static_cast<index_t>(counts.size()) - 1;
  for (index_t b = 0; b < nblocks; ++b) counts[b + 1] += counts[b];
  for (index_t b = 1; b < nblocks; ++b)
    for (index_t i = starts[b]; i < starts[b + 1]; ++i)
      if (out.aggregate[i] >= 0) out.aggregate[i] += counts[b];
  out.count = counts[nblocks];
}

}  // namespace pamg::detail
