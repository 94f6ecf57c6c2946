// The seed's level 0 (A itself, float values as the cycle reads them): the backward sweep and
// the product y = A x in each row form of row_dot.hpp -- the branch on the odd entry, the odd
// entry masked (solve16), a fixed trip count with 3, 4 or 6 slots masked past the row's end,
// and the kept window (4 slots, the row's sum picked from memory).
// Serial, thread CPU, the forms alternating in one process, bitwise checked against the first.
// Not part of the build; against the branch's libpamg.a:
//   g++ -std=c++20 -O3 -fopenmp -I amg/include -I amg/src FILE.cpp build/amg/libpamg.a \
//       -lcholmod -lumfpack -lsuitesparseconfig -lfmt (add hypre/MPI if libpamg needs them)
//   OMP_NUM_THREADS=1 ./a.out /tmp/pamg_seed_1e6.petsc 15
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <string>
#include <type_traits>
#include <vector>

#include "pamg/io.hpp"
#include "pamg/kcycle.hpp"
#include "row_dot.hpp"
using namespace pamg;
using detail::RowForm;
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

// The first window form (not kept): the slots past the row's end masked to the signed zero
// that leaves the sum as it was (row_dot.hpp's masked_term), every slot on the chain.
template <bool Subtract, offset_t Slots>
inline double row_sum_masked(double s, const float* val, const index_t* col, const double* x,
                             offset_t begin, offset_t end, offset_t lo) {
  using U = std::make_unsigned_t<offset_t>;
  if (static_cast<U>(end - begin - lo) > static_cast<U>(Slots)) [[unlikely]]
    return detail::row_sum<Subtract, true>(s, val, col, x, begin, end);
  s = detail::row_sum<Subtract>(s, val, col, x, begin, begin + lo);
  offset_t k = begin + lo;
  const offset_t last = end - 1;
  for (offset_t j = 0; j < Slots; ++j, ++k) {
    const bool inside = k < end;
    const offset_t kt = inside ? k : last;
    const double t = detail::masked_term<Subtract>(static_cast<double>(val[kt]) * x[col[kt]], inside);
    s = Subtract ? s - t : s + t;
  }
  return s;
}

// Form 0 branch, 1 parity, 2 masked slots, 3 the library's window (the sums picked).
template <bool Subtract, int Form, offset_t Slots>
inline double sum(double s, const float* val, const index_t* col, const double* x, offset_t b,
                  offset_t e, offset_t lo) {
  if constexpr (Form == 0) return detail::row_sum<Subtract, false>(s, val, col, x, b, e);
  else if constexpr (Form == 1) return detail::row_sum<Subtract, true>(s, val, col, x, b, e);
  else if constexpr (Form == 2) return row_sum_masked<Subtract, Slots>(s, val, col, x, b, e, lo);
  else return detail::row_sum_window<Subtract, Slots>(s, val, col, x, b, e, lo);
}

template <int Form, offset_t Slots>
void backward(const CsrView& a, const float* val, const double* inv, const double* b, double* xp,
              const SmootherBlocks& sb, offset_t lo) {
  const index_t n = a.rows;
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  auto relax = [&](index_t i) {
    const double s = sum<true, Form, Slots>(b[i], val, col, xp, rp[i], rp[i + 1], lo);
    xp[i] += s * inv[i];
  };
  const index_t ncolors = static_cast<index_t>(sb.color_ptr.size()) - 1;
  for (index_t ci = 0; ci < ncolors; ++ci) {
    const index_t c = ncolors - 1 - ci;
    const index_t first = sb.color_ptr[c], count = sb.color_ptr[c + 1] - first;
    for (index_t q = 0; q < count / 2; ++q) {
      const index_t blk_a = sb.blocks[first + 2 * q], blk_b = sb.blocks[first + 2 * q + 1];
      const index_t lo_a = blk_a * sb.block_rows, hi_a = std::min(n, lo_a + sb.block_rows);
      const index_t lo_b = blk_b * sb.block_rows, hi_b = std::min(n, lo_b + sb.block_rows);
      const index_t both = std::min(hi_a - lo_a, hi_b - lo_b);
      for (index_t t = 1; t <= both; ++t) {
        relax(hi_a - t);
        relax(hi_b - t);
      }
      for (index_t i = hi_a - both - 1; i >= lo_a; --i) relax(i);
      for (index_t i = hi_b - both - 1; i >= lo_b; --i) relax(i);
    }
    if (count % 2 == 1) {
      const index_t blk = sb.blocks[first + count - 1];
      const index_t lo_r = blk * sb.block_rows, hi = std::min(n, lo_r + sb.block_rows);
      for (index_t i = hi - 1; i >= lo_r; --i) relax(i);
    }
  }
}

template <int Form, offset_t Slots>
void product(const CsrView& a, const float* val, const double* x, double* y, offset_t lo) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  for (index_t i = 0; i < a.rows; ++i) y[i] = sum<false, Form, Slots>(0.0, val, col, x, rp[i], rp[i + 1], lo);
}
}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "/tmp/pamg_seed_1e6.petsc";
  const int reps = argc > 2 ? std::stoi(argv[2]) : 15;
  const CsrMatrix m = read_matrix(path);
  const CsrView v = m.view();
  const std::vector<float> val32(m.val.begin(), m.val.end());
  std::vector<double> inv(v.rows, 1.0);
  for (index_t i = 0; i < v.rows; ++i)
    for (offset_t k = v.row_ptr[i]; k < v.row_ptr[i + 1]; ++k)
      if (v.col[k] == i) inv[i] = 1.0 / v.val[k];
  const SmootherBlocks sb = color_blocks(v, 16384);
  const std::size_t n = v.rows;
  std::vector<double> bvec(n, 1.0), x0(n), x(n), y(n), ref_x, ref_y;
  for (std::size_t i = 0; i < n; ++i) x0[i] = 1e-3 * static_cast<double>((i * 7919) % 1000);
  auto len = [&](index_t i) { return v.row_ptr[i + 1] - v.row_ptr[i]; };
  // The windows' lo as row_plan chooses it, or given (argv 3-5: lo for 3, 4 and 6 slots).
  offset_t lo3 = detail::row_plan<3>(v.rows, len).lo, lo4 = detail::row_plan<4>(v.rows, len).lo,
           lo6 = detail::row_plan<6>(v.rows, len).lo;
  if (argc > 5) lo3 = std::stol(argv[3]), lo4 = std::stol(argv[4]), lo6 = std::stol(argv[5]);
  for (int t = 0; t < 64; ++t) std::printf("%ld ", long(len(static_cast<index_t>(std::int64_t{t} * v.rows / 64))));
  std::printf("\n");
  std::printf("plans: lo3 %ld lo4 %ld lo6 %ld (form4 %d)\n", long(lo3), long(lo4), long(lo6),
              int(detail::row_plan<4>(v.rows, len).form));
  constexpr int kForms = 6;
  const char* names[kForms] = {"branch", "parity", "masked3", "masked4", "masked6", "pick4"};
  std::vector<double> tb[kForms], tp[kForms];
  for (int r = 0; r < reps; ++r)
    for (int f = 0; f < kForms; ++f) {
      x = x0;
      double t0 = tcpu();
      switch (f) {
        case 0: backward<0, 0>(v, val32.data(), inv.data(), bvec.data(), x.data(), sb, 0); break;
        case 1: backward<1, 0>(v, val32.data(), inv.data(), bvec.data(), x.data(), sb, 0); break;
        case 2: backward<2, 3>(v, val32.data(), inv.data(), bvec.data(), x.data(), sb, lo3); break;
        case 3: backward<2, 4>(v, val32.data(), inv.data(), bvec.data(), x.data(), sb, lo4); break;
        case 4: backward<2, 6>(v, val32.data(), inv.data(), bvec.data(), x.data(), sb, lo6); break;
        case 5: backward<3, 4>(v, val32.data(), inv.data(), bvec.data(), x.data(), sb, lo4); break;
      }
      tb[f].push_back(tcpu() - t0);
      t0 = tcpu();
      switch (f) {
        case 0: product<0, 0>(v, val32.data(), x0.data(), y.data(), 0); break;
        case 1: product<1, 0>(v, val32.data(), x0.data(), y.data(), 0); break;
        case 2: product<2, 3>(v, val32.data(), x0.data(), y.data(), lo3); break;
        case 3: product<2, 4>(v, val32.data(), x0.data(), y.data(), lo4); break;
        case 4: product<2, 6>(v, val32.data(), x0.data(), y.data(), lo6); break;
        case 5: product<3, 4>(v, val32.data(), x0.data(), y.data(), lo4); break;
      }
      tp[f].push_back(tcpu() - t0);
      if (f == 0) ref_x = x, ref_y = y;
      else if (x != ref_x || y != ref_y) std::printf("form %s NOT BITWISE\n", names[f]);
    }
  for (int f = 0; f < kForms; ++f)
    std::printf("%s,backward_ms %.3f (min %.3f),product_ms %.3f (min %.3f)\n", names[f],
                median(tb[f]) * 1e3, *std::min_element(tb[f].begin(), tb[f].end()) * 1e3,
                median(tp[f]) * 1e3, *std::min_element(tp[f].begin(), tp[f].end()) * 1e3);
}
