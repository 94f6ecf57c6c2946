// Per-kernel thread CPU of level 0's sweeps with a.col against the 16-bit offsets, alternating.
// Not part of the build (README.md); against a libpamg.a (for offsets_micro: the experiment's,
// experiment_row_offsets16.patch applied):
//   g++ -std=c++20 -O3 -fopenmp -I amg/include -I amg/src FILE.cpp build/amg/libpamg.a -lcholmod \
//       -lumfpack -lsuitesparseconfig -lHYPRE -L/usr/lib/x86_64-linux-gnu/openmpi/lib -lmpi -lfmt
//   OMP_NUM_THREADS=1 ./a.out /tmp/pamg_seed_1e6.petsc 15 [LEVELS]
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>
#include "pamg/cycle_kernels.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/io.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/params.hpp"
namespace {
double tcpu() { timespec ts{}; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts); return ts.tv_sec + 1e-9 * ts.tv_nsec; }
double median(std::vector<double> v) { std::sort(v.begin(), v.end()); return v[v.size() / 2]; }
}
int main(int argc, char** argv) {
  using namespace pamg;
  const std::string path = argc > 1 ? argv[1] : "/tmp/pamg_seed_1e6.petsc";
  const int reps = argc > 2 ? std::stoi(argv[2]) : 15;
  const int levels = argc > 3 ? std::stoi(argv[3]) : 2;
  const CsrMatrix a = read_matrix(path);
  HierarchyParams hp;
  hp.aggregation.kind = AggregationKind::quality;
  hp.symmetry = Symmetry::symmetric;
  Hierarchy h(a.view(), hp);
  std::printf("level,kernel,columns,median_ms,min_ms\n");
  for (int k = 0; k < levels; ++k) {
    const Level& l = h.level(k);
    const CsrView v = l.a.view();
    const SmootherBlocks sb = color_blocks(v, 16384);
    const auto ranges = first_sweep_ranges(v, sb);
    const auto off = row_offsets16(v);
    if (off.empty()) { std::printf("# level %d: offsets do not fit\n", k); continue; }
    const std::size_t n = v.rows;
    std::vector<double> b(n, 1.0), x(n), x2(n);
    std::vector<double> t[2][2];
    for (int r = 0; r < reps; ++r)
      for (int p = 0; p < 2; ++p) {
        const std::span<const std::int16_t> o = p ? std::span<const std::int16_t>(off) : std::span<const std::int16_t>();
        std::fill(x.begin(), x.end(), 0.0);
        double t0 = tcpu();
        gauss_seidel_forward_from_zero(v, l.val32, l.inv_diag, b, x, sb, ranges, o);
        t[0][p].push_back(tcpu() - t0);
        t0 = tcpu();
        gauss_seidel_backward(v, l.val32, l.inv_diag, b, x, sb, o);
        t[1][p].push_back(tcpu() - t0);
        if (p == 0) x2 = x; else if (x != x2) { std::printf("NOT BITWISE\n"); return 1; }
      }
    const char* kn[2] = {"first_sweep", "backward_sweep"};
    for (int q = 0; q < 2; ++q)
      for (int p = 0; p < 2; ++p)
        std::printf("%d,%s,%s,%.3f,%.3f\n", k, kn[q], p ? "int16" : "int32", median(t[q][p]) * 1e3,
                    *std::min_element(t[q][p].begin(), t[q][p].end()) * 1e3);
  }
}
