// order15, session 15: a timing harness (kept as a result, not built by CMake) for the order in
// which level 0's values pass of Hierarchy::remap reads the fine rows. It builds the dam-break
// hierarchy (PA-AMG defaults, symmetric) on a matrix, takes level 0's aggregates, and times three
// passes that all make the float copy, 1/a_ii, the float test and the Galerkin sums on the kept
// coarse pattern (no restricted upper part, no row checks: both are the same work in any order):
//   agg      main's loop (galerkin_values.cpp): aggregate by aggregate, where[] markers, hit[]
//   natural  rows 0..n-1 streamed, each entry's coarse sum scattered through a per-entry coarse
//            position kept from the last step (pos[k]), each row first compared with the last
//            step's columns (kept_col) so that a row whose pattern changed would be detected
//   split    a streaming row-order loop for the float copy, 1/a_ii and the float test, then the
//            aggregate-order loop for the sums alone
// Each coarse entry is summed from its member rows in increasing order, then by column, in all
// three: the harness checks that the coarse values, float copies and 1/a_ii are bitwise equal.
// Build (from a configured and built worktree):
//   c++ -O3 -DNDEBUG -fopenmp -std=c++20 -Iamg/include -Iamg/src
//     bench/results/order15_s15/values_order_bench.cpp build/amg/libpamg.a
//     /usr/lib/x86_64-linux-gnu/libcholmod.so /usr/lib/x86_64-linux-gnu/libumfpack.so
//     /usr/lib/x86_64-linux-gnu/libsuitesparseconfig.so /usr/lib/x86_64-linux-gnu/libfmt.so
//     -o /tmp/values_order_bench   (one command)
//   OMP_NUM_THREADS=1 /tmp/values_order_bench /tmp/order15_mps21k.petsc 200 [--upper]
// --upper: agg and natural also make a restricted upper part (a model of the K-cycle's: blocks
// of 64 rows, even blocks relaxed first), natural at each row's place in the last step's layout
// (kept per row: start and count; a row whose count differs would void the layout). No split.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/io.hpp"

using namespace pamg;

namespace {

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Out {
  std::vector<double> cval, inv;
  std::vector<float> v32;
  bool fits = true, held = true;
  // The restricted upper part (with --upper): per aggregate, its member rows' entries relaxed
  // after the row, as galerkin_values.cpp stores them (col, -float(v)).
  std::vector<index_t> ucol;
  std::vector<float> uval;
  std::vector<offset_t> urp;
};

// A block order like the smoother's: blocks of kBlock rows, relaxed even blocks first, then odd
// ones (rank), so that "relaxed after row i" has the branch pattern of a coloured sweep.
constexpr index_t kBlock = 64;
std::vector<index_t> g_rank;
bool g_upper = false;
inline bool later(index_t i, index_t j) {
  const index_t bi = i / kBlock, bj = j / kBlock;
  return bi == bj ? j > i : g_rank[bj] > g_rank[bi];
}
// natural: where row i's upper entries go (kept from the last step's layout) and how many.
std::vector<offset_t> g_ustart;
std::vector<index_t> g_ucount;

inline bool fits_float(double v) {
  const double av = std::abs(v);
  return (av == 0.0) | ((av >= 1e-30) & (av <= 1e30));
}

// main's loop, without the upper part, the ranges and the checks.
void pass_agg(const CsrView& a, const index_t* agg, const std::vector<index_t>& mptr,
              const std::vector<index_t>& mem, const CsrMatrix& c, std::vector<offset_t>& where,
              Out& o) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* val = a.val.data();
  const offset_t* crp = c.row_ptr.data();
  const index_t* ccol = c.col.data();
  double* cval = o.cval.data();
  float* v32 = o.v32.data();
  double* inv = o.inv.data();
  bool fits = true, held_all = true;
  for (index_t i = 0; i < a.rows; ++i)  // the rows left out of every aggregate
    if (agg[i] < 0) {
      inv[i] = 0.0;
      for (offset_t k = rp[i]; k < rp[i + 1]; ++k) {
        if (col[k] == i) inv[i] = 1.0 / val[k];
        fits &= fits_float(val[k]);
        v32[k] = static_cast<float>(val[k]);
      }
    }
  std::vector<unsigned char> hit;
  const index_t nc = c.rows;
  o.ucol.clear(), o.uval.clear();
  o.urp.assign(static_cast<std::size_t>(nc) + 1, 0);
  for (index_t ic = 0; ic < nc; ++ic) {
    const offset_t cs = crp[ic], ce = crp[ic + 1];
    bool held = true;
    hit.assign(static_cast<std::size_t>(ce - cs), 0);
    for (offset_t p = cs; p < ce; ++p) where[ccol[p]] = p, cval[p] = 0.0;
    for (index_t m = mptr[ic]; m < mptr[ic + 1]; ++m) {
      const index_t i = mem[m];
      inv[i] = 0.0;
      bool row_fits = true;
      for (offset_t k = rp[i]; k < rp[i + 1]; ++k) {
        const index_t j = col[k];
        const double v = val[k];
        row_fits &= fits_float(v);
        v32[k] = static_cast<float>(v);
        if (j == i) inv[i] = 1.0 / v;
        else if (g_upper && later(i, j)) o.ucol.push_back(j), o.uval.push_back(-static_cast<float>(v));
        const index_t jc = agg[j];
        if (jc < 0 || !held) continue;
        const offset_t p = where[jc];
        if (p < cs || p >= ce || ccol[p] != jc) {
          held = false;
          continue;
        }
        cval[p] += v;
        hit[p - cs] = 1;
      }
      fits = fits && row_fits;
    }
    o.urp[ic + 1] = static_cast<offset_t>(o.ucol.size());
    if (held) {
      offset_t touched = 0;
      for (offset_t p = cs; p < ce; ++p) touched += hit[p - cs];
      held = touched == ce - cs;
    }
    held_all = held_all && held;
  }
  o.fits = fits;
  o.held = held_all;
}

// Natural order: pos[k] = the position in coarse.val of entry k's term (-1: none), kept from the
// last step with that step's columns (kept_col, kept_ptr). A row whose columns differ would need
// its positions found anew (here: flagged, never the case on the identity remap).
void pass_natural(const CsrView& a, const index_t* agg, const CsrMatrix& c,
                  const std::vector<offset_t>& kept_ptr, const std::vector<index_t>& kept_col,
                  const std::vector<std::int32_t>& pos, Out& o) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* val = a.val.data();
  const index_t* kc = kept_col.data();
  const std::int32_t* ps = pos.data();
  (void)c;  // the positions were made on its pattern
  double* cval = o.cval.data();
  float* v32 = o.v32.data();
  double* inv = o.inv.data();
  std::fill(o.cval.begin(), o.cval.end(), 0.0);
  bool fits = true, same = true;
  for (index_t i = 0; i < a.rows; ++i) {
    const offset_t b = rp[i], e = rp[i + 1];
    int differ = (b != kept_ptr[i]) | (e != kept_ptr[i + 1]);
    if (!differ)
      for (offset_t k = b; k < e; ++k) differ |= col[k] != kc[k];
    same = same && !differ;
    inv[i] = 0.0;
    bool row_fits = true;
    const bool up = g_upper && agg[i] >= 0;  // rows out of every aggregate restrict to nothing
    offset_t u = up ? g_ustart[i] : 0;
    const offset_t u0 = u;
    for (offset_t k = b; k < e; ++k) {
      const double v = val[k];
      const index_t j = col[k];
      row_fits &= fits_float(v);
      v32[k] = static_cast<float>(v);
      if (j == i) inv[i] = 1.0 / v;
      else if (up && later(i, j)) o.ucol[u] = j, o.uval[u] = -static_cast<float>(v), ++u;
      const std::int32_t p = ps[k];
      if (p >= 0) cval[p] += v;
    }
    if (up) same = same && u - u0 == g_ucount[i];  // the kept layout held
    fits = fits && row_fits;
  }
  o.fits = fits;
  o.held = same;
}

// Split: the row-order streaming loop, then the sums alone in aggregate order.
void pass_split(const CsrView& a, const index_t* agg, const std::vector<index_t>& mptr,
                const std::vector<index_t>& mem, const CsrMatrix& c, std::vector<offset_t>& where,
                Out& o) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* val = a.val.data();
  float* v32 = o.v32.data();
  double* inv = o.inv.data();
  bool fits = true;
  for (index_t i = 0; i < a.rows; ++i) {
    inv[i] = 0.0;
    bool row_fits = true;
    for (offset_t k = rp[i]; k < rp[i + 1]; ++k) {
      if (col[k] == i) inv[i] = 1.0 / val[k];
      row_fits &= fits_float(val[k]);
      v32[k] = static_cast<float>(val[k]);
    }
    fits = fits && row_fits;
  }
  const offset_t* crp = c.row_ptr.data();
  const index_t* ccol = c.col.data();
  double* cval = o.cval.data();
  std::vector<unsigned char> hit;
  bool held_all = true;
  for (index_t ic = 0; ic < c.rows; ++ic) {
    const offset_t cs = crp[ic], ce = crp[ic + 1];
    bool held = true;
    hit.assign(static_cast<std::size_t>(ce - cs), 0);
    for (offset_t p = cs; p < ce; ++p) where[ccol[p]] = p, cval[p] = 0.0;
    for (index_t m = mptr[ic]; m < mptr[ic + 1]; ++m) {
      const index_t i = mem[m];
      for (offset_t k = rp[i]; k < rp[i + 1]; ++k) {
        const index_t jc = agg[col[k]];
        if (jc < 0 || !held) continue;
        const offset_t p = where[jc];
        if (p < cs || p >= ce || ccol[p] != jc) {
          held = false;
          continue;
        }
        cval[p] += val[k];
        hit[p - cs] = 1;
      }
    }
    if (held) {
      offset_t touched = 0;
      for (offset_t p = cs; p < ce; ++p) touched += hit[p - cs];
      held = touched == ce - cs;
    }
    held_all = held_all && held;
  }
  o.fits = fits;
  o.held = held_all;
}

bool same_bits(const Out& x, const Out& y) {
  return x.cval.size() == y.cval.size() &&
         std::memcmp(x.cval.data(), y.cval.data(), x.cval.size() * sizeof(double)) == 0 &&
         std::memcmp(x.inv.data(), y.inv.data(), x.inv.size() * sizeof(double)) == 0 &&
         std::memcmp(x.v32.data(), y.v32.data(), x.v32.size() * sizeof(float)) == 0 &&
         x.fits == y.fits && x.held == y.held && x.ucol == y.ucol &&
         (x.uval.empty() ||
          std::memcmp(x.uval.data(), y.uval.data(), x.uval.size() * sizeof(float)) == 0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: values_order_bench MATRIX [REPEATS]\n");
    return 2;
  }
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 200;
  g_upper = argc > 3 && std::strcmp(argv[3], "--upper") == 0;
  const CsrMatrix a = read_matrix(argv[1]);
  HierarchyParams hp;
  hp.symmetry = Symmetry::symmetric;
  const Hierarchy h(a.view(), hp);
  const Level& l0 = h.level(0);
  const CsrMatrix& c = h.level(1).a;
  const index_t* agg = l0.to_coarse.aggregate.data();
  // The per-entry coarse positions, as a kept array would be made when the pattern is kept.
  std::vector<std::int32_t> pos(static_cast<std::size_t>(a.nnz()), -1);
  for (index_t i = 0; i < a.rows; ++i) {
    const index_t ic = agg[i];
    if (ic < 0) continue;
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const index_t jc = agg[a.col[k]];
      if (jc < 0) continue;
      const auto* b = c.col.data() + c.row_ptr[ic];
      const auto* e = c.col.data() + c.row_ptr[ic + 1];
      const auto* f = std::lower_bound(b, e, jc);
      if (f == e || *f != jc) return std::fprintf(stderr, "pattern lacks an entry\n"), 1;
      pos[k] = static_cast<std::int32_t>(f - c.col.data());
    }
  }
  const std::vector<offset_t> kept_ptr(a.row_ptr.begin(), a.row_ptr.end());
  const std::vector<index_t> kept_col(a.col.begin(), a.col.end());
  auto make = [&] {
    Out o;
    o.cval.assign(c.val.size(), 0.0);
    o.inv.assign(static_cast<std::size_t>(a.rows), 0.0);
    o.v32.assign(static_cast<std::size_t>(a.nnz()), 0.0f);
    return o;
  };
  Out oa = make(), on = make(), os = make();
  std::vector<offset_t> where(static_cast<std::size_t>(c.rows), -1);
  const index_t nb = (a.rows + kBlock - 1) / kBlock;
  g_rank.resize(static_cast<std::size_t>(nb));
  for (index_t q = 0; q < nb; ++q) g_rank[q] = q % 2 == 0 ? q / 2 : (nb + 1) / 2 + q / 2;
  if (g_upper) {  // the last step's layout, from one aggregate-order pass
    pass_agg(a.view(), agg, l0.members_ptr, l0.members, c, where, oa);
    g_ustart.assign(static_cast<std::size_t>(a.rows), 0);
    g_ucount.assign(static_cast<std::size_t>(a.rows), 0);
    for (index_t ic = 0; ic < c.rows; ++ic) {
      offset_t at = oa.urp[ic];
      for (index_t m = l0.members_ptr[ic]; m < l0.members_ptr[ic + 1]; ++m) {
        const index_t i = l0.members[m];
        index_t n = 0;
        for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
          n += a.col[k] != i && later(i, a.col[k]);
        g_ustart[i] = at, g_ucount[i] = n, at += n;
      }
    }
    on.ucol = oa.ucol, on.uval = oa.uval, on.urp = oa.urp;  // the natural pass writes in place
    os.ucol = oa.ucol, os.uval = oa.uval, os.urp = oa.urp;  // split: not timed with the upper part
  }
  std::vector<double> ta, tn, ts;
  for (int r = 0; r < repeats; ++r) {  // interleaved: the same load on all three
    double t0 = cpu_now();
    pass_agg(a.view(), agg, l0.members_ptr, l0.members, c, where, oa);
    double t1 = cpu_now();
    pass_natural(a.view(), agg, c, kept_ptr, kept_col, pos, on);
    double t2 = cpu_now();
    if (!g_upper) pass_split(a.view(), agg, l0.members_ptr, l0.members, c, where, os);
    double t3 = cpu_now();
    ta.push_back(t1 - t0), tn.push_back(t2 - t1), ts.push_back(t3 - t2);
  }
  // galerkin() on the composed aggregates: the sums remap() makes (the setup sums per pass).
  const CsrMatrix g = galerkin(a.view(), l0.to_coarse);
  const bool bitwise = same_bits(oa, on) && (g_upper || same_bits(oa, os)) && g.val.size() == oa.cval.size() &&
                       std::memcmp(oa.cval.data(), g.val.data(), g.val.size() * 8) == 0;
  auto report = [](const char* name, std::vector<double> t) {
    std::sort(t.begin(), t.end());
    std::printf("%s,%zu,%.4f,%.4f\n", name, t.size(), t.front() * 1e3, t[t.size() / 2] * 1e3);
  };
  std::printf("# %s: %d rows, %lld entries, %d coarse rows, %lld coarse entries\n", argv[1],
              a.rows, static_cast<long long>(a.nnz()), c.rows,
              static_cast<long long>(c.nnz()));
  std::printf("# bitwise equal (coarse values = galerkin()'s, float copy, 1/a_ii): %s\n",
              bitwise ? "yes" : "NO");
  std::printf("pass,repeats,min_cpu_ms,median_cpu_ms\n");
  report("agg", ta);
  report("natural", tn);
  if (!g_upper) report("split", ts);
  else std::printf("# with a restricted upper part of %zu entries\n", oa.ucol.size());
  return bitwise ? 0 : 1;
}
