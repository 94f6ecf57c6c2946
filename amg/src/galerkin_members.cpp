// The members of each aggregate for galerkin() (galerkin_members.hpp).
#include "galerkin_members.hpp"

#include <algorithm>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pamg::detail {

AggregateMembers group_members(const Aggregates& agg, int nthreads) {
  const index_t nc = agg.count;
  const auto n = static_cast<index_t>(agg.aggregate.size());
  const index_t* aggregate = agg.aggregate.data();
  AggregateMembers out{HugeBuffer<index_t>(static_cast<std::size_t>(nc) + 1), {}};
  index_t* ptr = out.ptr.data();
  if (nthreads <= 1) {
    std::fill(ptr, ptr + nc + 1, 0);
    for (index_t i = 0; i < n; ++i)
      if (aggregate[i] >= 0) ++ptr[aggregate[i] + 1];
    for (index_t c = 0; c < nc; ++c) ptr[c + 1] += ptr[c];
    out.members = HugeBuffer<index_t>(static_cast<std::size_t>(ptr[nc]));
    std::vector<index_t> next(ptr, ptr + nc);
    index_t* members = out.members.data();
    for (index_t i = 0; i < n; ++i)
      if (aggregate[i] >= 0) members[next[aggregate[i]]++] = i;
    return out;
  }
  // Thread t counts the rows [row(t), row(t + 1)) per aggregate in its own slice of counts,
  // which then becomes where its first member of each aggregate goes: aggregate c's members
  // from thread 0's rows, then thread 1's, ... so in increasing row order, as the serial sort.
  // The slices are first touched by their threads (a HugeBuffer is not initialised). On the
  // seed the serial sort was 2-14 ms of thread 0 alone (log, "Session 12: the Galerkin kernel").
  HugeBuffer<index_t> counts(static_cast<std::size_t>(nc) * static_cast<std::size_t>(nthreads));
  std::vector<index_t> range_total(static_cast<std::size_t>(nthreads));
  auto part = [](index_t total, int t, int threads) {
    return static_cast<index_t>(static_cast<long long>(total) * t / threads);
  };
#pragma omp parallel num_threads(nthreads)
  {
    int t = 0, threads = 1;  // the team may be smaller than asked: the ranges follow the team
#ifdef _OPENMP
    t = omp_get_thread_num();
    threads = omp_get_num_threads();
#endif
    index_t* count = counts.data() + static_cast<std::size_t>(nc) * t;
    std::fill(count, count + nc, 0);
    for (index_t i = part(n, t, threads); i < part(n, t + 1, threads); ++i)
      if (aggregate[i] >= 0) ++count[aggregate[i]];
#pragma omp barrier
    // The prefix over aggregates, each thread over its range of them: the range's total, then
    // its offset from the ranges before, then the offsets per aggregate and thread.
    const index_t c0 = part(nc, t, threads), c1 = part(nc, t + 1, threads);
    index_t sum = 0;
    for (int u = 0; u < threads; ++u)
      for (index_t c = c0; c < c1; ++c) sum += counts[static_cast<std::size_t>(nc) * u + c];
    range_total[t] = sum;
#pragma omp barrier
    index_t base = 0;
    for (int u = 0; u < t; ++u) base += range_total[u];
    for (index_t c = c0; c < c1; ++c) {
      ptr[c] = base;
      for (int u = 0; u < threads; ++u) {
        index_t& k = counts[static_cast<std::size_t>(nc) * u + c];
        const index_t here = k;
        k = base;
        base += here;
      }
    }
    if (t == threads - 1) ptr[nc] = base;
#pragma omp barrier
#pragma omp single
    out.members = HugeBuffer<index_t>(static_cast<std::size_t>(ptr[nc]));
    index_t* members = out.members.data();
    for (index_t i = part(n, t, threads); i < part(n, t + 1, threads); ++i)
      if (aggregate[i] >= 0) members[count[aggregate[i]]++] = i;
  }
  return out;
}

}  // namespace pamg::detail
