#pragma once
// Pairing in row blocks (the parallel variants). The blocks are set by the matrix and
// AggregationParams::block_rows, never by the thread count, so the aggregates are the same at
// any number of threads. Each block numbers its aggregates from 0 and stores its count in
// counts[b + 1]; number_block_aggregates turns the per-block numbers into one numbering.
#include <cstddef>
#include <vector>

#include "pamg/aggregation.hpp"
#include "parallel.hpp"

namespace pamg::detail {

// starts[b] .. starts[b + 1]: the rows of block b (pairing_block_starts).
inline void number_block_aggregates(std::vector<index_t>& counts,
                                    const std::vector<index_t>& starts, Aggregates& out) {
  const auto nblocks = static_cast<index_t>(counts.size()) - 1;
  const auto n = static_cast<std::ptrdiff_t>(out.aggregate.size());
  for (index_t b = 0; b < nblocks; ++b) counts[b + 1] += counts[b];
  if (nblocks > 1) {
#pragma omp parallel for schedule(dynamic, 1) if (n > kParallelRows)
    for (index_t b = 1; b < nblocks; ++b)
      for (index_t i = starts[b]; i < starts[b + 1]; ++i)
        if (out.aggregate[i] >= 0) out.aggregate[i] += counts[b];
  }
  out.count = counts[nblocks];
}

}  // namespace pamg::detail
