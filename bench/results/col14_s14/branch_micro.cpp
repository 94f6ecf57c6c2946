// Level 0's backward sweep: the library's against copies of its loop with the row length's
// branches taken out (a fixed number of entries per row, the ones past the row's end masked to
// +0.0, which leaves the sum bitwise as it was). Serial (1 thread), thread CPU, alternating.
// Not part of the build (README.md); against a libpamg.a (for offsets_micro: the experiment's,
// experiment_row_offsets16.patch applied):
//   g++ -std=c++20 -O3 -fopenmp -I amg/include -I amg/src FILE.cpp build/amg/libpamg.a -lcholmod \
//       -lumfpack -lsuitesparseconfig -lHYPRE -L/usr/lib/x86_64-linux-gnu/openmpi/lib -lmpi -lfmt
//   OMP_NUM_THREADS=1 ./a.out /tmp/pamg_seed_1e6.petsc 15 [LEVELS]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>
#include "pamg/cycle_kernels.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/io.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/params.hpp"
#include "row_dot.hpp"
using namespace pamg;
namespace {
double tcpu() { timespec ts{}; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts); return ts.tv_sec + 1e-9 * ts.tv_nsec; }
double median(std::vector<double> v) { std::sort(v.begin(), v.end()); return v[v.size() / 2]; }

template <int Fixed, int Sure>
inline double row_masked(double s, const float* val, const index_t* col, const double* x, offset_t b, offset_t e) {
  // Sure entries unconditionally (the row has at least Sure: checked by the caller), then up
  // to Fixed masked, then a loop for the rest.
  offset_t k = b;
  for (int t = 0; t < Sure; ++t, ++k) s -= static_cast<double>(val[k]) * x[col[k]];
  for (int t = Sure; t < Fixed; ++t, ++k) {
    const double p = static_cast<double>(val[k]) * x[col[k]];
    s -= k < e ? p : 0.0;
  }
  for (; k < e; ++k) s -= static_cast<double>(val[k]) * x[col[k]];
  return s;
}

template <int Variant>
void backward(const CsrView& a, const float* val, const double* inv, const double* b, double* xp,
              const SmootherBlocks& sb, offset_t safe_end) {
  const index_t n = a.rows;
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  auto relax = [&](index_t i) {
    double s = b[i];
    const offset_t e = rp[i + 1], bb = rp[i];
    if constexpr (Variant == 0) {
      s = detail::row_sum<true>(s, val, col, xp, bb, e);
    } else if constexpr (Variant == 1) {
      if (e - bb >= 10 && bb + 16 <= safe_end) s = row_masked<16, 10>(s, val, col, xp, bb, e);
      else s = detail::row_sum<true>(s, val, col, xp, bb, e);
    } else {
      if (e - bb >= 10 && bb + 14 <= safe_end) s = row_masked<14, 10>(s, val, col, xp, bb, e);
      else s = detail::row_sum<true>(s, val, col, xp, bb, e);
    }
    xp[i] += s * inv[i];
  };
  auto sweep_pair = [&](index_t blk_a, index_t blk_b) {
    const index_t lo_a = blk_a * sb.block_rows, hi_a = std::min(n, lo_a + sb.block_rows);
    const index_t lo_b = blk_b * sb.block_rows, hi_b = std::min(n, lo_b + sb.block_rows);
    const index_t both = std::min(hi_a - lo_a, hi_b - lo_b);
    for (index_t t = 1; t <= both; ++t) { relax(hi_a - t); relax(hi_b - t); }
    for (index_t i = hi_a - both - 1; i >= lo_a; --i) relax(i);
    for (index_t i = hi_b - both - 1; i >= lo_b; --i) relax(i);
  };
  const index_t ncolors = static_cast<index_t>(sb.color_ptr.size()) - 1;
  for (index_t ci = 0; ci < ncolors; ++ci) {
    const index_t c = ncolors - 1 - ci;
    const index_t first = sb.color_ptr[c], count = sb.color_ptr[c + 1] - first;
    for (index_t q = 0; q < count / 2; ++q) sweep_pair(sb.blocks[first + 2 * q], sb.blocks[first + 2 * q + 1]);
    if (count % 2 == 1) {
      const index_t blk = sb.blocks[first + count - 1];
      const index_t lo = blk * sb.block_rows, hi = std::min(n, lo + sb.block_rows);
      for (index_t i = hi - 1; i >= lo; --i) relax(i);
    }
  }
}
}  // namespace
int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "/tmp/pamg_seed_1e6.petsc";
  const int reps = argc > 2 ? std::stoi(argv[2]) : 15;
  const CsrMatrix a = read_matrix(path);
  HierarchyParams hp;
  hp.aggregation.kind = AggregationKind::quality;
  hp.symmetry = Symmetry::symmetric;
  Hierarchy h(a.view(), hp);
  const Level& l = h.level(0);
  const CsrView v = l.a.view();
  const SmootherBlocks sb = color_blocks(v, 16384);
  const std::size_t n = v.rows;
  std::vector<double> bvec(n, 1.0), x0(n), x(n);
  for (std::size_t i = 0; i < n; ++i) x0[i] = std::sin(0.001 * i);
  std::vector<double> t[4];
  std::vector<double> ref;
  for (int r = 0; r < reps; ++r)
    for (int p = 0; p < 4; ++p) {
      x = x0;
      const double t0 = tcpu();
      if (p == 0) gauss_seidel_backward(v, l.val32, l.inv_diag, bvec, x, sb);
      if (p == 1) backward<0>(v, l.val32.data(), l.inv_diag.data(), bvec.data(), x.data(), sb, v.nnz());
      if (p == 2) backward<1>(v, l.val32.data(), l.inv_diag.data(), bvec.data(), x.data(), sb, v.nnz());
      if (p == 3) backward<2>(v, l.val32.data(), l.inv_diag.data(), bvec.data(), x.data(), sb, v.nnz());
      t[p].push_back(tcpu() - t0);
      if (p == 0) ref = x; else if (x != ref) { std::printf("variant %d NOT BITWISE\n", p); }
    }
  const char* names[4] = {"library", "copy", "fixed16_sure10", "fixed14_sure10"};
  for (int p = 0; p < 4; ++p)
    std::printf("backward,%s,%.3f,%.3f\n", names[p], median(t[p]) * 1e3, *std::min_element(t[p].begin(), t[p].end()) * 1e3);
}
