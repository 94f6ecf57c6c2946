#include "pamg/quality_aggregation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "block_numbering.hpp"
#include "large_arrays.hpp"
#include "pairing_rows.hpp"
#include "pamg/error.hpp"
#include "pamg/huge_vector.hpp"
#include "parallel.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pamg {

// Napov & Notay (2012), section 4 (and AGMG's pairing). Their two-grid bound is
// max_G mu(G), with for each aggregate G
//   mu(G) = sup_v  v^T M_G (I - P_G) v / v^T A_G v,
// where
//   A_G = A restricted to G with the couplings leaving G moved onto the diagonal (what can be
//         split off A per aggregate leaving a positive semidefinite remainder for an M-matrix):
//         (A_G)_ii = a_ii + sum_{k not in G} a_ik;
//   M_G = 2 D_G, D_G the diagonal of A on G (the factor 2 is the smoother bound of the paper);
//   P_G = 1 (1^T M_G 1)^{-1} 1^T M_G, the M_G-orthogonal projector onto the constant on G.
// For G = {i, j}, with t_i = a_ii - s_i = a_ii + sum_{k != i} a_ik the row sum:
//   A_G = [t_i - a_ij, a_ij; a_ij, t_j - a_ij],
//   M_G (I - P_G) = 2 (1/a_ii + 1/a_jj)^{-1} e e^T, e = (1, -1)  (rank one: I - P_G kills 1),
// so mu = 2 (1/a_ii + 1/a_jj)^{-1} e^T A_G^{-1} e, and e^T A_G^{-1} e = (t_i + t_j) /
// (t_i t_j - a_ij (t_i + t_j)) gives
//   mu({i, j}) = [2 / (1/a_ii + 1/a_jj)] / [-a_ij + 1 / (1/t_i + 1/t_j)].
// A_G is positive definite exactly when t_i + t_j > 0 and the denominator is positive; for
// t_i = t_j = 0 (interior rows of a Neumann-like operator) A_G is singular on the constant,
// which P_G removes, and the same formula holds with 1/(1/t_i + 1/t_j) = 0.
// A negative row sum (the symmetric part of an upwind M-matrix whose wind varies; rounding of
// a zero sum) would make A_G indefinite: it is taken as zero, as AGMG's splitting is meant for
// weakly diagonally dominant rows. Positive couplings give a non-positive denominator: never a
// pair.
namespace {

// pair_quality from 1/a_ii, 1/a_jj (the same quotients pair_quality takes) and t_i, t_j already
// raised to zero: the pairing loop computes 1/a_ii once per row instead of twice per candidate.
// Branch-free where the branch is a coin toss: on a matrix with zero row sums (MPS, Neumann)
// the sign of each rounded t_j is one, so the harmonic mean's quotient is always formed and
// selected away when a t is zero.
inline double pair_quality_inv(double inv_i, double inv_j, double a_ij, double t_i, double t_j) {
  constexpr double never = std::numeric_limits<double>::infinity();
  if (!(inv_i > 0 && inv_j > 0)) return never;
  const double sum = t_i + t_j;
  const double quotient = t_i * t_j / (sum > 0 ? sum : 1.0);
  const double harmonic = t_i > 0 && t_j > 0 ? quotient : 0.0;
  const double denominator = -a_ij + harmonic;
  if (!(denominator > 0)) return never;
  return 2.0 / (inv_i + inv_j) / denominator;
}

}  // namespace

double pair_quality(double a_ii, double a_jj, double a_ij, double t_i, double t_j) {
  if (!(a_ii > 0 && a_jj > 0)) return std::numeric_limits<double>::infinity();
  return pair_quality_inv(1.0 / a_ii, 1.0 / a_jj, a_ij, std::max(t_i, 0.0), std::max(t_j, 0.0));
}

std::vector<double> symmetric_row_sums(const CsrView& a, bool symmetric) {
  // Advised as a large array: 2 000 page faults fewer for the seed's 10^6 rows.
  std::vector<double> t = detail::large_vector<double>(a.rows, 0.0);
#pragma omp parallel for schedule(static) if (a.rows > detail::kParallelRows)
  for (index_t i = 0; i < a.rows; ++i) {
    double s = 0;
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) s += a.val[k];
    t[i] = s;
  }
  if (symmetric) return t;
  // (row sum + column sum) / 2; the column sums are scattered serially (cheap next to the
  // pairing, and the same at any thread count).
  std::vector<double> colsum(a.rows, 0.0);
  for (index_t i = 0; i < a.rows; ++i)
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) colsum[a.col[k]] += a.val[k];
  for (index_t i = 0; i < a.rows; ++i) t[i] = 0.5 * (t[i] + colsum[i]);
  return t;
}

std::vector<double> aggregate_sums(const Aggregates& agg, std::span<const double> values) {
  if (values.size() != agg.aggregate.size())
    throw Error("aggregate_sums: " + std::to_string(values.size()) + " values for " +
                std::to_string(agg.aggregate.size()) + " rows");
  std::vector<double> out(agg.count, 0.0);
  for (std::size_t i = 0; i < values.size(); ++i)
    if (agg.aggregate[i] >= 0) out[agg.aggregate[i]] += values[i];
  return out;
}

namespace {

// std::max(t, 0.0), bitwise (-0.0 and NaN stay), without a branch: on a matrix with zero row
// sums (MPS, Neumann) the sign of each rounded t is a coin toss, and as a branch GCC made of
// std::max it was a third of the scan's time (session 16).
inline double non_negative(double t) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_max_sd(_mm_setzero_pd(), _mm_set_sd(t)));  // 0 > t ? 0 : t
#else
  return std::max(t, 0.0);
#endif
}

// One pass over the rows for 1/a_ii (where a_ii > 0, else 0: no pair with that row), the rows
// left out, the crossing steps of the block cuts (held in `crossing` until the cuts are placed,
// as in pairwise_aggregation) and lower[i], the entries of row i of s not above the diagonal
// (clamped at 255), where the pairing's candidates end; with sums_out (a symmetric matrix), the
// row sums too, symmetric_row_sums' bitwise (its pass over the matrix of its own cost about one
// fine SpMV on the seed's matrix).
template <bool Dominance, bool Sums>
void scan_rows(const CsrView& a, const CsrView& s, bool symmetric, double delta,
               double* sums_out, bool blocked,
               double* inv, char* marked, index_t* crossing, std::uint8_t* lower) {
  const index_t n = a.rows;
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* val = a.val.data();
#pragma omp parallel for schedule(static) if (n > detail::kParallelRows)
  for (index_t i = 0; i < n; ++i) {
    const detail::RowScan r =
        detail::scan_row_entries<Dominance, Sums>(col, val, rp[i], rp[i + 1], i, delta);
    if constexpr (Sums) sums_out[i] = r.sum;
    inv[i] = r.diag > 0 ? 1.0 / r.diag : 0.0;
    marked[i] = Dominance && r.dominant;
    if (blocked) crossing[i] = symmetric ? r.crossing : detail::crossing_step(s, i);
    const index_t not_above = symmetric ? static_cast<index_t>(rp[i + 1] - rp[i]) - r.above
                                        : detail::entries_not_above(s, i);
    lower[i] = static_cast<std::uint8_t>(std::min<index_t>(not_above, 255));
  }
}

// The smallest mu({i, j}) over the candidates (j, a_ij) of row i, the first in column order
// among equals; -1 when every mu is infinite. Two candidates a step in SSE2 (the three
// quotients of each mu were the loop's latency); each mu is pair_quality_inv's, the same
// operations in the same order, so the choice is bitwise the scalar one's.
index_t best_candidate(double inv_i, double t_i, const index_t* cj, const double* cv,
                       std::size_t nc, const double* inv, const double* sums, double& best) {
  constexpr double never = std::numeric_limits<double>::infinity();
  index_t partner = -1;
  best = never;
  std::size_t c = 0;
#if defined(__SSE2__)
  alignas(16) double mu[2];
  const __m128d vi = _mm_set1_pd(inv_i), ti = _mm_set1_pd(t_i), zero = _mm_setzero_pd();
  const __m128d one = _mm_set1_pd(1.0), two = _mm_set1_pd(2.0), inf = _mm_set1_pd(never);
  const __m128d ti_positive = _mm_cmpgt_pd(ti, zero);
  for (; c + 1 < nc; c += 2) {
    const index_t j0 = cj[c], j1 = cj[c + 1];
    const __m128d vj = _mm_set_pd(inv[j1], inv[j0]);
    const __m128d tj = _mm_max_pd(zero, _mm_set_pd(sums[j1], sums[j0]));  // non_negative
    const __m128d sum = _mm_add_pd(ti, tj);
    const __m128d sum_positive = _mm_cmpgt_pd(sum, zero);
    const __m128d divisor = _mm_or_pd(_mm_and_pd(sum_positive, sum),
                                      _mm_andnot_pd(sum_positive, one));
    const __m128d quotient = _mm_div_pd(_mm_mul_pd(ti, tj), divisor);
    const __m128d harmonic =
        _mm_and_pd(_mm_and_pd(ti_positive, _mm_cmpgt_pd(tj, zero)), quotient);
    const __m128d denominator = _mm_sub_pd(harmonic, _mm_loadu_pd(cv + c));
    const __m128d q = _mm_div_pd(_mm_div_pd(two, _mm_add_pd(vi, vj)), denominator);
    const __m128d ok = _mm_and_pd(_mm_cmpgt_pd(vj, zero), _mm_cmpgt_pd(denominator, zero));
    _mm_store_pd(mu, _mm_or_pd(_mm_and_pd(ok, q), _mm_andnot_pd(ok, inf)));
    for (int h = 0; h < 2; ++h) {
      const bool better = mu[h] < best;
      best = better ? mu[h] : best;
      partner = better ? cj[c + h] : partner;
    }
  }
#endif
  for (; c < nc; ++c) {
    const index_t j = cj[c];
    const double m = pair_quality_inv(inv_i, inv[j], cv[c], t_i, non_negative(sums[j]));
    const bool better = m < best;
    best = better ? m : best;
    partner = better ? cj[c] : partner;
  }
  return partner;
}

Aggregates quality_pass(const CsrView& a, const AggregationParams& p, bool exclude_dominant,
                        bool symmetric, std::span<const double> row_sums,
                        const QualityLevel* level, double* sums_out) {
  const index_t n = a.rows;
  if (p.block_rows < 0) throw Error("aggregation: block_rows must be >= 0");
  if (!(p.quality_bound > 0)) throw Error("aggregation: quality_bound must be > 0");
  if (sums_out == nullptr && row_sums.size() != static_cast<std::size_t>(n))
    throw Error("quality_aggregation: " + std::to_string(row_sums.size()) +
                " row sums for a matrix of " + std::to_string(n) + " rows");
  CsrMatrix sym_storage;
  if (!symmetric) sym_storage = symmetric_part(a);
  const CsrView s = symmetric ? a : sym_storage.view();

  Aggregates out;
  detail::assign_large(out.aggregate, n, index_t{-1});
  std::vector<char> marked = detail::large_vector<char>(n, 0);
  // Every entry is written by the scan.
  const detail::HugeBuffer<double> inv(static_cast<std::size_t>(n));
  // Clamped at 255: skipping fewer entries than there are below the diagonal only reads more.
  const detail::HugeBuffer<std::uint8_t> lower(static_cast<std::size_t>(n));
  // One pass over the rows for the diagonal, the rows left out (as in pairwise_aggregation:
  // a_ii >= delta sum_j |a_ij|, and empty rows) and the crossing counts of the block cuts.
  const bool blocked = p.block_rows > 0 && p.block_rows < n;
  const std::span<index_t> crossing(out.aggregate);
  const double delta = p.diagonal_dominance;
  if (exclude_dominant && sums_out)
    scan_rows<true, true>(a, s, symmetric, delta, sums_out, blocked, inv.data(),
                          marked.data(), crossing.data(), lower.data());
  else if (exclude_dominant)
    scan_rows<true, false>(a, s, symmetric, delta, sums_out, blocked, inv.data(),
                           marked.data(), crossing.data(), lower.data());
  else if (sums_out)
    scan_rows<false, true>(a, s, symmetric, delta, sums_out, blocked, inv.data(),
                           marked.data(), crossing.data(), lower.data());
  else
    scan_rows<false, false>(a, s, symmetric, delta, sums_out, blocked, inv.data(),
                            marked.data(), crossing.data(), lower.data());

  const std::vector<index_t> starts =
      blocked ? detail::starts_from_crossing(crossing, p.block_rows) : std::vector<index_t>{0, n};
  const auto nblocks = static_cast<index_t>(starts.size()) - 1;
  std::vector<index_t> counts(static_cast<std::size_t>(nblocks) + 1, 0);
  const double* sums = sums_out != nullptr ? sums_out : row_sums.data();
  const offset_t* rp = s.row_ptr.data();
  const index_t* col = s.col.data();
  constexpr index_t kAhead = 16;  // rows: the prefetch distance of the candidates' entries
  const double* val = s.val.data();
  char* mark = marked.data();
  index_t* aggregate = out.aggregate.data();
#pragma omp parallel for schedule(dynamic, 1) if (nblocks > 1 && n > detail::kParallelRows)
  for (index_t b = 0; b < nblocks; ++b) {
    const index_t lo = starts[b], hi = starts[b + 1];
    const auto width = static_cast<unsigned>(hi - lo);
    std::fill(aggregate + lo, aggregate + hi, index_t{-1});
    index_t count = 0;
    std::vector<index_t> union_rows;  // level rows of i and its partner (exact quality)
    std::vector<index_t> cand_col;    // the candidates of row i: column and coupling
    std::vector<double> cand_val;
    // Natural order, as AGMG: every row before i is marked, so a partner always comes after
    // i and the aggregates are numbered in the order of their first row.
    for (index_t i = lo; i < hi; ++i) {
      if (mark[i]) continue;
      if (i + kAhead < hi) {
        const offset_t k = rp[i + kAhead] + lower[i + kAhead];
        __builtin_prefetch(col + k);
        __builtin_prefetch(val + k);
        __builtin_prefetch(val + k + 8);
      }
      index_t partner = -1;
      double best = std::numeric_limits<double>::infinity();
      const double inv_i = inv[i];
      if (inv_i > 0) {  // else every mu is infinite
        // The candidates first, without branches (whether a neighbour is still unmarked is a
        // coin toss): in the block, not i, unmarked, a nonzero coupling. Another block's marks
        // are never read (that block pairs meanwhile): outside the block, i's own is. Only the
        // entries above the diagonal can be candidates (every row before i is marked): the
        // loop skips the others, half of each row (session 16).
        const offset_t begin = rp[i] + lower[i], end = rp[i + 1];
        if (cand_col.size() < static_cast<std::size_t>(end - begin)) {
          cand_col.resize(static_cast<std::size_t>(end - begin));
          cand_val.resize(static_cast<std::size_t>(end - begin));
        }
        index_t* cj = cand_col.data();
        double* cv = cand_val.data();
        std::size_t nc = 0;
        for (offset_t k = begin; k < end; ++k) {
          const index_t j = col[k];
          const double v = val[k];
          const bool in = static_cast<unsigned>(j - lo) < width;
          cj[nc] = j;
          cv[nc] = v;
          nc += in & (j != i) & (mark[in ? j : i] == 0) & (v != 0);
        }
        partner = best_candidate(inv_i, non_negative(sums[i]), cj, cv, nc, inv.data(), sums, best);
      }
      aggregate[i] = count;
      mark[i] = 1;
      // Exact check (AGMG): the partner chosen by the estimate, then the union's own mu from
      // the level's entries; rejected, i stays alone (only the best candidate is tested: one
      // dense eigenproblem per row instead of one per neighbour).
      if (partner >= 0 && best < p.quality_bound && level != nullptr) {
        union_rows.assign(level->members.begin() + level->members_ptr[i],
                          level->members.begin() + level->members_ptr[i + 1]);
        union_rows.insert(union_rows.end(), level->members.begin() + level->members_ptr[partner],
                          level->members.begin() + level->members_ptr[partner + 1]);
        if (!(level_aggregate_quality(*level, union_rows) < p.quality_bound)) partner = -1;
      }
      if (partner >= 0 && best < p.quality_bound) {
        aggregate[partner] = count;
        mark[partner] = 1;
      }
      ++count;
    }
    counts[b + 1] = count;
  }
  detail::number_block_aggregates(counts, starts, out);
  return out;
}

}  // namespace

Aggregates quality_aggregation(const CsrView& a, const AggregationParams& p, bool exclude_dominant,
                               bool symmetric, std::span<const double> row_sums,
                               const QualityLevel* level) {
  return quality_pass(a, p, exclude_dominant, symmetric, row_sums, level, nullptr);
}

Aggregates quality_aggregation_with_sums(const CsrView& a, const AggregationParams& p,
                                         bool exclude_dominant, std::vector<double>& row_sums) {
  detail::resize_large(row_sums, a.rows);
  return quality_pass(a, p, exclude_dominant, true, {}, nullptr, row_sums.data());
}

}  // namespace pamg
