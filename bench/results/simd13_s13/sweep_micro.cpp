// Per-kernel CPU time of the K-cycle's row kernels on the levels of a matrix's hierarchy, built
// as pamg::Solver builds it under auto for a symmetric matrix (quality pairing, float values in
// the cycle). Each kernel is timed by the thread's CPU clock, `reps` times. Built against a
// library (main's, the branch's); with -DROW_KERNEL_VARIANTS against the experiment patch
// (experiment_row_kernels.patch), whose variants alternate inside one process. A dependent
// chain of additions calibrates the FP-add latency, so that a row's time can be read in add
// latencies (the chain model). Not part of the build (README.md):
//   g++ -std=c++20 -O3 -fopenmp -I amg/include -I amg/src -I /usr/include/eigen3 sweep_micro.cpp \
//       build/amg/libpamg.a -lcholmod -lumfpack -lHYPRE -lmpi -o sweep_micro
//   sweep_micro MATRIX REPS LEVELS LABEL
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
double tcpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
// Seconds per dependent double addition (its latency).
double add_latency() {
  volatile double seed = 1e-300;
  double s = seed, d = seed;
  const long n = 200000000;
  double best = 1e9;
  for (int r = 0; r < 3; ++r) {
    const double t0 = tcpu();
    for (long i = 0; i < n; ++i) {
      s += d;
      asm volatile("" : "+x"(s));
    }
    best = std::min(best, (tcpu() - t0) / n);
  }
  seed = s;
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace pamg;
  const std::string path = argc > 1 ? argv[1] : "/tmp/pamg_seed_1e6.petsc";
  const int reps = argc > 2 ? std::stoi(argv[2]) : 10;
  const int max_levels = argc > 3 ? std::stoi(argv[3]) : 3;
  const double lat = add_latency();
  std::printf("# add latency %.3f ns\n", lat * 1e9);
  const CsrMatrix a = read_matrix(path);
  HierarchyParams hp;
  hp.aggregation.kind = AggregationKind::quality;
  hp.symmetry = Symmetry::symmetric;
  Hierarchy h(a.view(), hp);
#ifdef ROW_KERNEL_VARIANTS
  const std::vector<std::string> paths = {"chain", "two", "four", "avx2"};
#else
  const std::vector<std::string> paths = {argc > 4 ? argv[4] : "library"};
#endif
  std::printf("level,rows,nnz,kernel,path,median_ms,min_ms,ns_per_row,add_latencies_per_row\n");
  for (int k = 0; k < std::min(max_levels, h.num_levels() - 1); ++k) {
    const Level& l = h.level(k);
    const CsrView v = l.a.view();
    const SmootherBlocks sb = color_blocks(v, 16384);
    const auto ranges = first_sweep_ranges(v, sb);
    const RestrictedUpper ru = restricted_upper(v, l.val32, sb, l.members_ptr, l.members);
    const std::size_t n = v.rows;
    std::vector<double> b(n, 1.0), x(n), y(n), rc(ru.rows), x2(n);
    const char* names[5] = {"first_sweep", "restrict", "backward_sweep", "spmv_dots_float",
                            "spmv_dots_double"};
    std::vector<std::vector<std::vector<double>>> t(
        5, std::vector<std::vector<double>>(paths.size()));
    for (int r = 0; r < reps; ++r)
      for (std::size_t p = 0; p < paths.size(); ++p) {
#ifdef ROW_KERNEL_VARIANTS
        const RowKernels ks[4] = {RowKernels::chain, RowKernels::two, RowKernels::generic,
                                  RowKernels::avx2};
        set_row_kernels(ks[p]);
#endif
        std::fill(x.begin(), x.end(), 0.0);
        double t0 = tcpu();
        gauss_seidel_forward_from_zero(v, l.val32, l.inv_diag, b, x, sb, ranges);
        t[0][p].push_back(tcpu() - t0);
        t0 = tcpu();
        restrict_after_forward_sweep(ru, x, rc);
        t[1][p].push_back(tcpu() - t0);
        t0 = tcpu();
        gauss_seidel_backward(v, l.val32, l.inv_diag, b, x, sb);
        t[2][p].push_back(tcpu() - t0);
        double d[1];
        t0 = tcpu();
        spmv_dots(v, l.val32, x, y, {{x, y}}, d);
        t[3][p].push_back(tcpu() - t0);
        t0 = tcpu();
        spmv_dots(v, {}, x, x2, {{x, x2}}, d);
        t[4][p].push_back(tcpu() - t0);
      }
    for (int q = 0; q < 5; ++q)
      for (std::size_t p = 0; p < paths.size(); ++p) {
        const double med = median(t[q][p]);
        const double rows = q == 1 ? static_cast<double>(ru.rows) : static_cast<double>(n);
        std::printf("%d,%zu,%lld,%s,%s,%.3f,%.3f,%.2f,%.2f\n", k, n,
                    static_cast<long long>(q == 1 ? ru.nnz() : v.nnz()), names[q],
                    paths[p].c_str(), med * 1e3,
                    *std::min_element(t[q][p].begin(), t[q][p].end()) * 1e3, med / rows * 1e9,
                    med / rows / lat);
      }
  }
  return 0;
}
