#pragma once
// The fine rows of each aggregate, grouped by aggregate (a counting sort) and in increasing row
// order within each: galerkin() builds the coarse rows from them, each independently of the
// others, and sums a row's terms in this order, so the order is part of its bitwise result.
#include "pamg/aggregation.hpp"
#include "pamg/huge_vector.hpp"

namespace pamg::detail {

struct AggregateMembers {
  HugeBuffer<index_t> ptr;      // agg.count + 1 entries: aggregate c's rows are
  HugeBuffer<index_t> members;  // members[ptr[c] .. ptr[c + 1])
};

// With nthreads > 1 the three passes (count, prefix, scatter) run on that many threads (per-
// thread counts over contiguous row ranges, so the order is the serial one).
AggregateMembers group_members(const Aggregates& agg, int nthreads);

}  // namespace pamg::detail
