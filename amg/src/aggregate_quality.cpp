#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pamg/error.hpp"
#include "pamg/quality_aggregation.hpp"

namespace pamg {

namespace {

// Largest eigenvalue of a small symmetric matrix c (n x n, row-major) by cyclic Jacobi
// rotations: exact to rounding for the n <= 15 of an aggregate, no convergence tuning.
double largest_eigenvalue(std::vector<double>& c, int n) {
  if (n == 1) return c[0];
  if (n == 2) {  // closed form
    const double h = 0.5 * (c[0] + c[3]), g = 0.5 * (c[0] - c[3]);
    return h + std::sqrt(g * g + c[1] * c[2]);
  }
  // Off-diagonal entries below 1e-12 of the diagonal leave an error of 1e-24 in the eigenvalues.
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = 0, diag = 0;
    for (int p = 0; p < n; ++p) {
      diag += c[p * n + p] * c[p * n + p];
      for (int q = p + 1; q < n; ++q) off += c[p * n + q] * c[p * n + q];
    }
    if (off <= 1e-24 * diag) break;
    for (int p = 0; p < n; ++p)
      for (int q = p + 1; q < n; ++q) {
        const double apq = c[p * n + q];
        if (apq == 0) continue;
        const double theta = (c[q * n + q] - c[p * n + p]) / (2 * apq);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double cs = 1 / std::sqrt(t * t + 1), sn = t * cs;
        for (int k = 0; k < n; ++k) {  // columns p, q
          const double kp = c[k * n + p], kq = c[k * n + q];
          c[k * n + p] = cs * kp - sn * kq;
          c[k * n + q] = sn * kp + cs * kq;
        }
        for (int k = 0; k < n; ++k) {  // rows p, q
          const double pk = c[p * n + k], qk = c[q * n + k];
          c[p * n + k] = cs * pk - sn * qk;
          c[q * n + k] = sn * pk + cs * qk;
        }
      }
  }
  double best = -std::numeric_limits<double>::infinity();
  for (int p = 0; p < n; ++p) best = std::max(best, c[p * n + p]);
  return best;
}

}  // namespace

// mu(G) = sup_v v^T M_G (I - P_G) v / v^T A_G v (quality_aggregation.cpp has the definitions).
// The numerator does not change when a constant is added to v, so mu is the largest eigenvalue
// of N y = mu S y on the quotient by the constants: write v = (y, 0) + c 1 (y: the first m - 1
// entries) and take the c that minimises v^T A_G v, i.e.
//   N = [M (I - P)] restricted to the first m - 1 rows and columns,
//     = 2 D - 2 d d^T / sum(d)   (M = 2 D, P = 1 1^T M / (1^T M 1), d = diag(D)),
//   S = A_QQ - A_Q1 A_1Q / (1^T A_G 1), with A_G 1 = t (the row sums) and 1^T A_G 1 = sum(t);
//   for sum(t) = 0, A_G 1 = 0 and S = A_QQ.
// S not positive definite: A_G is not positive definite off the constant, never an aggregate.
// For m = 2 this is pair_quality's closed form.
double aggregate_quality(std::span<const double> a_g, std::span<const double> d,
                         std::span<const double> t_in) {
  constexpr double never = std::numeric_limits<double>::infinity();
  const auto m = static_cast<int>(d.size());
  if (a_g.size() != d.size() * d.size() || t_in.size() != d.size())
    throw Error("aggregate_quality: " + std::to_string(a_g.size()) + " entries, " +
                std::to_string(d.size()) + " diagonals and " + std::to_string(t_in.size()) +
                " row sums do not make one square aggregate");
  if (m <= 1) return 0.0;  // a singleton: no coarse error to bound
  // Scratch reused per thread: the pairing calls this for every candidate of a later pass.
  thread_local std::vector<double> t, s, nmat;
  t.assign(t_in.begin(), t_in.end());
  double dsum = 0, tsum = 0, scale = 0;
  for (int i = 0; i < m; ++i) {
    if (!(d[i] > 0)) return never;
    t[i] = std::max(t[i], 0.0);  // as in pair_quality: a negative row sum counts as zero
    dsum += d[i];
    tsum += t[i];
    scale = std::max(scale, std::abs(a_g[i * m + i]));
  }
  const int n = m - 1;
  s.resize(static_cast<std::size_t>(n) * n);
  nmat.resize(s.size());
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      s[a * n + b] = a_g[a * m + b] - (tsum > 0 ? t[a] * t[b] / tsum : 0.0);
      nmat[a * n + b] = (a == b ? 2 * d[a] : 0.0) - 2 * d[a] * d[b] / dsum;
    }
  // S = L L^T (in place, lower triangle).
  for (int j = 0; j < n; ++j) {
    double p = s[j * n + j];
    for (int k = 0; k < j; ++k) p -= s[j * n + k] * s[j * n + k];
    if (!(p > 1e-13 * scale)) return never;
    const double l = std::sqrt(p);
    s[j * n + j] = l;
    for (int i = j + 1; i < n; ++i) {
      double q = s[i * n + j];
      for (int k = 0; k < j; ++k) q -= s[i * n + k] * s[j * n + k];
      s[i * n + j] = q / l;
    }
  }
  // C = L^{-1} N L^{-T}: columns of L^{-1} N by forward substitution, then the rows.
  auto forward = [&](std::vector<double>& x) {  // x := L^{-1} x, column by column
    for (int col = 0; col < n; ++col)
      for (int i = 0; i < n; ++i) {
        double v = x[i * n + col];
        for (int k = 0; k < i; ++k) v -= s[i * n + k] * x[k * n + col];
        x[i * n + col] = v / s[i * n + i];
      }
  };
  forward(nmat);  // L^{-1} N
  for (int i = 0; i < n; ++i)  // transpose: (L^{-1} N)^T = N L^{-T}
    for (int j = i + 1; j < n; ++j) std::swap(nmat[i * n + j], nmat[j * n + i]);
  forward(nmat);  // L^{-1} N L^{-T}
  for (int i = 0; i < n; ++i)  // symmetrise the rounding
    for (int j = i + 1; j < n; ++j)
      nmat[i * n + j] = nmat[j * n + i] = 0.5 * (nmat[i * n + j] + nmat[j * n + i]);
  return largest_eigenvalue(nmat, n);
}

double level_aggregate_quality(const QualityLevel& level, std::span<const index_t> rows) {
  const auto m = rows.size();
  thread_local std::vector<double> a_g, d, t;  // reused: called for every candidate
  a_g.assign(m * m, 0.0);
  d.resize(m);
  t.resize(m);
  for (std::size_t a = 0; a < m; ++a) {
    const index_t i = rows[a];
    d[a] = level.diag[i];
    t[a] = std::max(level.row_sums[i], 0.0);
    double inside = 0;  // sum of the couplings to the other rows of G
    for (offset_t k = level.s.row_ptr[i]; k < level.s.row_ptr[i + 1]; ++k) {
      const index_t j = level.s.col[k];
      if (j == i) continue;
      const auto b = std::find(rows.begin(), rows.end(), j);
      if (b == rows.end()) continue;
      a_g[a * m + static_cast<std::size_t>(b - rows.begin())] = level.s.val[k];
      inside += level.s.val[k];
    }
    a_g[a * m + a] = t[a] - inside;  // a_ii + sum over k outside G of a_ik
  }
  return aggregate_quality(a_g, d, t);
}

ExactQuality::ExactQuality(const CsrView& a, bool symmetric, std::span<const double> row_sums)
    : row_sums_(row_sums.begin(), row_sums.end()) {
  if (row_sums.size() != static_cast<std::size_t>(a.rows))
    throw Error("ExactQuality: " + std::to_string(row_sums.size()) + " row sums for " +
                std::to_string(a.rows) + " rows");
  if (!symmetric) sym_ = symmetric_part(a);
  s_ = symmetric ? a : sym_.view();
  diag_.assign(a.rows, 0.0);
  for (index_t i = 0; i < a.rows; ++i)
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] == i) diag_[i] = a.val[k];
}

QualityLevel ExactQuality::level(std::span<const Aggregates> passes) {
  if (passes.empty()) throw Error("ExactQuality: no pass to compose");
  Aggregates agg = passes[0];
  for (std::size_t p = 1; p < passes.size(); ++p) agg = compose(agg, passes[p]);
  members_ptr_.assign(static_cast<std::size_t>(agg.count) + 1, 0);
  for (index_t c : agg.aggregate)
    if (c >= 0) ++members_ptr_[c + 1];
  for (index_t c = 0; c < agg.count; ++c) members_ptr_[c + 1] += members_ptr_[c];
  members_.assign(members_ptr_[agg.count], 0);
  std::vector<index_t> next(members_ptr_.begin(), members_ptr_.end() - 1);
  for (std::size_t i = 0; i < agg.aggregate.size(); ++i)
    if (agg.aggregate[i] >= 0) members_[next[agg.aggregate[i]]++] = static_cast<index_t>(i);
  return {s_, diag_, row_sums_, members_ptr_, members_};
}

}  // namespace pamg
