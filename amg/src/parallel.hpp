#pragma once
// When a loop is worth a parallel region. A region costs microseconds on an idle machine but can
// cost a scheduler time slice when the other core is busy (a spinning thread waits for a
// descheduled one): measured on these shared 2-core machines, 2 threads ran the 10^6 Poisson solve
// 3x slower than 1 thread with small thresholds. So only loops over large levels go parallel.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace pamg::detail {

// Loops over matrix rows (several flops and memory streams per row).
inline constexpr std::ptrdiff_t kParallelRows = 50000;
// Loops over vector entries. The same bound as for rows: with a higher one, levels between the
// two bounds alternated parallel matrix loops with serial vector loops, and on a loaded machine
// the 2-thread solve at 64009 unknowns ran 4-9x slower than the 1-thread one (bench/results).
inline constexpr std::ptrdiff_t kParallelEntries = kParallelRows;

// k sums over [0, n), taken chunk by chunk: body(begin, end, sums) writes chunk [begin, end)'s k
// partial sums; out[p] is the sum of the chunks' p-th in chunk order. The chunk size, not the
// thread count, decides the rounding, so 1 and 2 threads give bitwise the same result.
template <class Body>
void chunked_sums(std::size_t n, std::size_t chunk, std::size_t k, double* out, Body&& body) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  thread_local std::vector<double> partial;
  partial.assign(std::max<std::size_t>(chunks, 1) * k, 0.0);
  double* part = partial.data();
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > kParallelEntries)
  for (std::size_t c = 0; c < chunks; ++c)
    body(c * chunk, std::min(n, c * chunk + chunk), part + c * k);
  for (std::size_t p = 0; p < k; ++p) {
    double s = 0.0;
    for (std::size_t c = 0; c < chunks; ++c) s += part[c * k + p];
    out[p] = s;
  }
}

}  // namespace pamg::detail
