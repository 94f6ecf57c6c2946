// Line Gauss-Seidel (kcycle.hpp, SmootherLines; docs/solver.md, "The line smoother").
// Why: on anisotropic diffusion the pairing aggregates along the strong direction (lines of 4
// rows) and point Gauss-Seidel leaves the errors that are smooth along the lines and oscillate
// across them; the two-grid method then has condition number 4.1 (eigen-estimate, 32 x 32,
// eps = 1e-3), about 18 CG iterations to 1e-8. Solving each strong line exactly makes the same
// two-grid method nearly exact (condition number 1.007).
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include "line_sweep.hpp"
#include "pamg/error.hpp"
#include "pamg/huge_vector.hpp"
#include "pamg/kcycle.hpp"
#include "parallel.hpp"

namespace pamg {
namespace {

// A row's strong couplings: its largest negative off-diagonal entry and a second one when that
// is at least kStrong of the largest, provided no third one is (at most two strong neighbours)
// and the strong ones carry kDominant of the row's off-diagonal sum (|a_ij|). Isotropic
// stencils (four or more equal neighbours) and MPS rows (many comparable neighbours) have none.
constexpr double kStrong = 0.25;
constexpr double kDominant = 0.75;

// Whether row i may have a strong pair: the strong entries (m1, and m2 <= m1) must carry
// kDominant of the off-diagonal sum, so 2 m1 >= kDominant * total is necessary. Without the
// branches of strong_pair's ranking (unpredictable on MPS rows, whose values are jittered: 4.4 ns
// an entry, 5 fine SpMV-equivalents on the seed's level 0, where no row has a pair), and with
// four partial sums; the margin covers their rounding against strong_pair's one sum, so a row
// refused here is one strong_pair refuses.
bool may_have_strong_pair(const CsrView& a, index_t i) {
  const offset_t b = a.row_ptr[i], e = a.row_ptr[i + 1];
  double t[4] = {0, 0, 0, 0}, m[4] = {0, 0, 0, 0};
  auto add = [&](int lane, offset_t k) {
    const bool off = a.col[k] != i;
    const double v = a.val[k];
    t[lane] += off ? std::abs(v) : 0.0;
    m[lane] = std::max(m[lane], off ? -v : 0.0);
  };
  offset_t k = b;
  for (; k + 4 <= e; k += 4)
    for (int lane = 0; lane < 4; ++lane) add(lane, k + lane);
  for (int lane = 0; k < e; ++k, ++lane) add(lane, k);
  const double total = (t[0] + t[1]) + (t[2] + t[3]);
  const double m1 = std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
  return 2.0 * m1 >= kDominant * total * (1.0 - 1e-10);
}

void strong_pair(const CsrView& a, index_t i, index_t& s1, index_t& s2) {
  s1 = s2 = -1;
  if (!may_have_strong_pair(a, i)) return;
  double m1 = 0, m2 = 0, m3 = 0, total = 0;
  for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
    const index_t j = a.col[k];
    if (j == i) continue;
    const double v = a.val[k];
    total += std::abs(v);
    if (!(v < 0)) continue;
    const double m = -v;
    if (m > m1) {
      m3 = m2;
      m2 = m1;
      s2 = s1;
      m1 = m;
      s1 = j;
    } else if (m > m2) {
      m3 = m2;
      m2 = m;
      s2 = j;
    } else if (m > m3) {
      m3 = m;
    }
  }
  if (s1 < 0 || m3 >= kStrong * m1) {
    s1 = s2 = -1;
    return;
  }
  double strong = m1;
  if (s2 >= 0 && m2 >= kStrong * m1)
    strong += m2;
  else
    s2 = -1;
  if (strong < kDominant * total) s1 = s2 = -1;
}

// a_ij, rounded to float when the sweeps read float values: the factors must be those of the
// matrix the sweeps and the cycle's residuals use, or the cycle is not symmetric (the near-
// singular tridiagonal parts amplify a 6e-8 difference: measured 1.6e-6 asymmetry).
double entry(const CsrView& a, index_t i, index_t j, bool float_values) {
  for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
    if (a.col[k] == j)
      return float_values ? static_cast<double>(static_cast<float>(a.val[k])) : a.val[k];
  return 0.0;
}

}  // namespace

bool find_lines(const CsrView& a, SmootherBlocks& sb, double min_fraction, bool float_values) {
  const index_t n = a.rows, br = sb.block_rows;
  if (br < 1) throw Error("find_lines: the blocks are not built");
  sb.lines = SmootherLines{};
  if (n == 0) return false;
  // A row lies in a line of two rows or more only if it has a link (below), and only if it has
  // a strong coupling: where too few rows have either, the lines cannot reach min_fraction and
  // the search stops before building them (on the seed's MPS matrix, whose rows have none, the
  // full search cost 7 fine SpMV-equivalents on level 0 and touched ~60 MB for lines it then
  // dropped). The answer is the full search's: units are only cut below, never joined.
  const auto too_few = [&](index_t rows) {
    return static_cast<double>(rows) < min_fraction * static_cast<double>(n);
  };
  // Written before they are read: not initialised.
  detail::HugeBuffer<index_t> s1(static_cast<std::size_t>(n)), s2(static_cast<std::size_t>(n));
  // In pieces, stopping as soon as the rows not yet looked at cannot bring the count to
  // min_fraction: the decision of the full count, at a little over half its cost where no row
  // has a pair (the seed's MPS levels: 1.7 fine SpMV-equivalents on level 0, session 13). One
  // parallel region, each thread its static share: a region per slice cost a scheduler time
  // slice each at 2 threads on the loaded machine. A piece adds its strong rows and its size to
  // one counter in one atomic step, so that any reading of it bounds the full count from above.
  constexpr index_t kPiece = 16384;
  std::atomic<std::uint64_t> counted{0};  // strong rows << 32 | rows looked at
  std::atomic<bool> refused{false};
#pragma omp parallel if (n > detail::kParallelRows)
  {
    const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
    const auto lo = static_cast<index_t>(n * t / nt), hi = static_cast<index_t>(n * (t + 1) / nt);
    for (index_t p = lo; p < hi && !refused.load(std::memory_order_relaxed); p += kPiece) {
      const index_t e = std::min(hi, p + kPiece);
      std::uint64_t found = 0;
      for (index_t i = p; i < e; ++i) {
        strong_pair(a, i, s1[i], s2[i]);
        found += s1[i] >= 0 ? 1 : 0;
      }
      const std::uint64_t now = counted.fetch_add(found << 32 | static_cast<std::uint64_t>(e - p)) +
                                (found << 32 | static_cast<std::uint64_t>(e - p));
      const auto strong = static_cast<index_t>(now >> 32), seen = static_cast<index_t>(now);
      if (too_few(strong + (n - seen))) refused.store(true, std::memory_order_relaxed);
    }
  }
  if (refused.load()) return false;
  const auto strong_rows = static_cast<index_t>(counted.load() >> 32);  // every row looked at
  if (too_few(strong_rows)) return false;
  // Links: mutual strong couplings within one block (a line never crosses a block, so that
  // the blocks of one colour stay independent). At most two per row. A link is mutual, so
  // every row of a unit of two rows or more has one.
  detail::HugeBuffer<index_t> l1(static_cast<std::size_t>(n)), l2(static_cast<std::size_t>(n));
  auto mutual = [&](index_t i, index_t j) {
    return j >= 0 && i / br == j / br && (s1[j] == i || s2[j] == i);
  };
  index_t linked_rows = 0;
#pragma omp parallel for schedule(static) reduction(+ : linked_rows) if (n > detail::kParallelRows)
  for (index_t i = 0; i < n; ++i) {
    l1[i] = l2[i] = -1;
    if (mutual(i, s1[i])) l1[i] = s1[i];
    if (mutual(i, s2[i])) (l1[i] < 0 ? l1[i] : l2[i]) = s2[i];
    linked_rows += l1[i] >= 0 ? 1 : 0;
  }
  if (too_few(linked_rows)) return false;
  SmootherLines& sl = sb.lines;
  sl.order.reserve(n);
  sl.unit_ptr.push_back(0);
  const index_t nb = (n + br - 1) / br;
  sl.block_unit.assign(static_cast<std::size_t>(nb) + 1, 0);
  std::vector<char> seen(n, 0);
  // Walks from `start` along the links, away from the link to `from`, until the line ends or
  // comes back (a closed loop is cut there: its last link is read as an outside coupling).
  auto walk = [&](index_t start) {
    index_t prev = -1, cur = start;
    while (cur >= 0 && !seen[cur]) {
      seen[cur] = 1;
      sl.order.push_back(cur);
      const index_t next = l1[cur] != prev ? l1[cur] : l2[cur];
      prev = cur;
      cur = next;
    }
    sl.unit_ptr.push_back(static_cast<index_t>(sl.order.size()));
  };
  index_t in_lines = 0;
  for (index_t blk = 0; blk < nb; ++blk) {
    const index_t lo = blk * br, hi = std::min(n, lo + br);
    // Units in the order of the row they are found from: rows with at most one link start a
    // line (or are one); rows left over lie on closed loops.
    for (index_t i = lo; i < hi; ++i)
      if (!seen[i] && (l1[i] < 0 || l2[i] < 0)) walk(i);
    for (index_t i = lo; i < hi; ++i)
      if (!seen[i]) walk(i);
    sl.block_unit[blk + 1] = static_cast<index_t>(sl.unit_ptr.size()) - 1;
  }
  // Thomas factors of each unit's tridiagonal part; a unit is cut where a pivot is not safely
  // positive (not met on M-matrices, whose tridiagonal parts are M-matrices too).
  const std::size_t np = sl.order.size();
  std::vector<double> sup(np, 0.0);  // the entry to the next row, until upper is formed
  sl.sub.assign(np, 0.0);
  sl.inv_denom.assign(np, 0.0);
  std::vector<index_t> cut_ptr{0};
  std::vector<index_t> cut_block(static_cast<std::size_t>(nb) + 1, 0);
  for (index_t blk = 0; blk < nb; ++blk) {
    for (index_t u = sl.block_unit[blk]; u < sl.block_unit[blk + 1]; ++u) {
      const index_t ps = sl.unit_ptr[u], pe = sl.unit_ptr[u + 1];
      index_t start = ps;
      for (index_t p = ps; p < pe; ++p) {
        const index_t i = sl.order[p];
        const double d = entry(a, i, i, float_values);
        double denom = d;
        if (p > start) {
          sl.sub[p] = entry(a, i, sl.order[p - 1], float_values);
          denom = d - sl.sub[p] * sup[p - 1] * sl.inv_denom[p - 1];
          if (!(denom > 1e-8 * std::abs(d))) {  // cut: p starts a new unit
            cut_ptr.push_back(p);
            start = p;
            sl.sub[p] = 0;
            denom = d;
          }
        }
        if (!(denom > 0) && !(denom < 0)) throw Error("line smoother: zero diagonal in row " +
                                                        std::to_string(i));
        sl.inv_denom[p] = 1.0 / denom;
        sup[p] = p + 1 < pe ? entry(a, i, sl.order[p + 1], float_values) : 0.0;
      }
      cut_ptr.push_back(pe);
    }
    cut_block[blk + 1] = static_cast<index_t>(cut_ptr.size()) - 1;
  }
  // The row before a cut is no longer coupled to the next one inside its unit.
  for (std::size_t u = 1; u + 1 < cut_ptr.size(); ++u) sup[cut_ptr[u] - 1] = 0.0;
  sl.upper.resize(np);
  for (std::size_t p = 0; p < np; ++p) sl.upper[p] = sup[p] * sl.inv_denom[p];
  sl.unit_ptr = std::move(cut_ptr);
  sl.block_unit = std::move(cut_block);
  for (std::size_t u = 0; u + 1 < sl.unit_ptr.size(); ++u)
    if (sl.unit_ptr[u + 1] - sl.unit_ptr[u] >= 2) in_lines += sl.unit_ptr[u + 1] - sl.unit_ptr[u];
  if (too_few(in_lines)) {
    sb.lines = SmootherLines{};
    return false;
  }
  sl.scratch.assign(np, 0.0);
  return true;
}

namespace detail {
namespace {

template <bool Forward, class V>
void sweep_lines(const CsrView& a, const V* val, std::span<const double> b, std::span<double> x,
                 const SmootherBlocks& sb) {
  const SmootherLines& sl = sb.lines;
  const index_t n = a.rows;
  if (static_cast<index_t>(sl.order.size()) != n)
    throw Error("line smoother: the lines were found for another matrix");
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const index_t* order = sl.order.data();
  double* xp = x.data();
  double* d = sl.scratch.data();
  const double* sub = sl.sub.data();
  const double* inv = sl.inv_denom.data();
  const double* up = sl.upper.data();
  // One unit, in correction form: the residual of each of its rows at the current x (the
  // unit's own rows still at their old values: they are written only after the solve), then
  // x += T^-1 r with T the unit's tridiagonal part. The same step as solving T x_new = b - (A -
  // T) x, without adding the tridiagonal terms back: the row loop is the point sweep's.
  auto solve_unit = [&](index_t u) {
    const index_t ps = sl.unit_ptr[u], pe = sl.unit_ptr[u + 1];
    double last = 0;
    for (index_t p = ps; p < pe; ++p) {
      const index_t i = order[p];
      double s = b[i];
      for (offset_t k = rp[i]; k < rp[i + 1]; ++k) s -= static_cast<double>(val[k]) * xp[col[k]];
      last = (s - sub[p] * last) * inv[p];
      d[p] = last;
    }
    double next = d[pe - 1];
    xp[order[pe - 1]] += next;
    for (index_t p = pe - 2; p >= ps; --p) {
      next = d[p] - up[p] * next;
      xp[order[p]] += next;
    }
  };
  auto sweep_block = [&](index_t blk) {
    const index_t ub = sl.block_unit[blk], ue = sl.block_unit[blk + 1];
    if constexpr (Forward)
      for (index_t u = ub; u < ue; ++u) solve_unit(u);
    else
      for (index_t u = ue - 1; u >= ub; --u) solve_unit(u);
  };
  const index_t ncolors = static_cast<index_t>(sb.color_ptr.size()) - 1;
  for (index_t ci = 0; ci < ncolors; ++ci) {
    const index_t c = Forward ? ci : ncolors - 1 - ci;
    const index_t first = sb.color_ptr[c], count = sb.color_ptr[c + 1] - first;
    // Blocks of one colour are not coupled, and each writes only its own part of d.
#pragma omp parallel for schedule(static) if (count > 1 && n > kParallelRows)
    for (index_t q = 0; q < count; ++q) sweep_block(sb.blocks[first + q]);
  }
}

}  // namespace

RestrictedUpper line_restricted_upper(const CsrView& a, std::span<const float> val32,
                                      const SmootherBlocks& sb,
                                      std::span<const index_t> members_ptr,
                                      std::span<const index_t> members) {
  const SmootherLines& sl = sb.lines;
  const index_t n = a.rows;
  if (static_cast<index_t>(sl.order.size()) != n) return {};
  for (index_t p = 0; p < n; ++p)
    if (sl.order[p] != p) return {};
  // With the sweep in row order, "later" is restricted_upper's: a later row of the block or a
  // later block. The line's own next row is left out of a copy of A, and the diagonal is
  // given the value the sweep read, so that restricted_upper adds no rounding entry for it.
  // The copy's arrays are written before they are read: uninitialised (huge-page) buffers.
  detail::HugeBuffer<char> has_next(static_cast<std::size_t>(n));
  std::fill(has_next.begin(), has_next.end(), 0);
  for (std::size_t u = 0; u + 1 < sl.unit_ptr.size(); ++u)
    for (index_t p = sl.unit_ptr[u]; p + 1 < sl.unit_ptr[u + 1]; ++p) has_next[p] = 1;
  const bool single = !val32.empty();
  detail::HugeBuffer<offset_t> rp(static_cast<std::size_t>(n) + 1);
  rp[0] = 0;
  for (index_t i = 0; i < n; ++i)
    rp[i + 1] = rp[i] + (a.row_ptr[i + 1] - a.row_ptr[i]) - (has_next[i] ? 1 : 0);
  const auto nnz = static_cast<std::size_t>(rp[n]);
  detail::HugeBuffer<index_t> col(nnz);
  detail::HugeBuffer<double> val(nnz);
  detail::HugeBuffer<float> v32(single ? nnz : 0);
#pragma omp parallel for schedule(static) if (n > detail::kParallelRows)
  for (index_t i = 0; i < n; ++i) {
    offset_t e = rp[i];
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const index_t j = a.col[k];
      if (has_next[i] && j == i + 1) continue;
      col[e] = j;
      val[e] = single && j == i ? static_cast<double>(val32[k]) : a.val[k];
      if (single) v32[e] = val32[k];
      ++e;
    }
  }
  const CsrView c{n, a.cols, rp.span(), col.span(), val.span()};
  return restricted_upper(c, std::span<const float>(v32.data(), v32.size()), sb, members_ptr,
                          members);
}

void line_sweep(const CsrView& a, const double* val, std::span<const double> b,
                std::span<double> x, const SmootherBlocks& sb, bool forward) {
  if (forward)
    sweep_lines<true>(a, val, b, x, sb);
  else
    sweep_lines<false>(a, val, b, x, sb);
}

void line_sweep(const CsrView& a, const float* val, std::span<const double> b,
                std::span<double> x, const SmootherBlocks& sb, bool forward) {
  if (forward)
    sweep_lines<true>(a, val, b, x, sb);
  else
    sweep_lines<false>(a, val, b, x, sb);
}

}  // namespace detail
}  // namespace pamg
