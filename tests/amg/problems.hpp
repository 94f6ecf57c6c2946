#pragma once
// Matrices shared by several test files.
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "pamg/gallery.hpp"

namespace pamg::testing {

// ||b - A x|| / ||b|| recomputed from x in long double (||b - A x|| when b = 0): rows scaled
// by 1e150 must not overflow in the check itself.
inline double true_relative_residual(const CsrMatrix& a, const std::vector<double>& b,
                                     const std::vector<double>& x) {
  long double rr = 0, bb = 0;
  for (index_t i = 0; i < a.rows; ++i) {
    long double ax = 0;
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      ax += static_cast<long double>(a.val[k]) * x[a.col[k]];
    const long double r = b[i] - ax;
    rr += r * r;
    bb += static_cast<long double>(b[i]) * b[i];
  }
  return bb > 0 ? static_cast<double>(std::sqrt(rr / bb)) : static_cast<double>(std::sqrt(rr));
}

// The identity row map 0, 1, ..., n - 1 (a remap onto the same rows).
inline std::vector<index_t> identity_map(index_t n) {
  std::vector<index_t> map(n);
  std::iota(map.begin(), map.end(), 0);
  return map;
}

// Uniform entries in (-1, 1), reproducible from the seed.
inline std::vector<double> random_vector(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

// 1 / a_ii per row (0 where a row has no diagonal entry): the smoother tests' inv_diag.
inline std::vector<double> inverse_diagonal(const CsrMatrix& a) {
  std::vector<double> inv(a.rows);
  for (index_t i = 0; i < a.rows; ++i)
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k)
      if (a.col[k] == i) inv[i] = 1 / a.val[k];
  return inv;
}

// The 5-point Laplacian with zero row sums (pure Neumann): singular, constants in its kernel.
inline CsrMatrix neumann_laplacian(index_t nx) {
  CsrMatrix a = gallery::poisson2d(nx, nx);
  for (index_t i = 0; i < a.rows; ++i) {
    double off = 0;
    offset_t diag = 0;
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      if (a.col[k] == i)
        diag = k;
      else
        off += a.val[k];
    }
    a.val[diag] = -off;
  }
  return a;
}

// A symmetric M-matrix with random couplings -u^3 (u uniform in [u_min, 1]: weights spread
// over many decades), three a row (the first to row i + 1 when `chain`), nonnegative row sums:
// an excess on every `excess_every`-th row (a "Dirichlet" part), zero row sums elsewhere.
struct RandomMMatrix {
  double u_min = 0.001;
  bool chain = false;
  index_t excess_every = 7;
  double excess = 0.3;
};
inline CsrMatrix random_m_matrix(index_t n, std::uint64_t seed, const RandomMMatrix& o = {}) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<index_t> pick(0, n - 1);
  std::uniform_real_distribution<double> u(o.u_min, 1.0);
  std::vector<index_t> ri, ci;
  std::vector<double> v, rowsum(n, 0.0);
  for (index_t i = 0; i < n; ++i)
    for (int e = 0; e < 3; ++e) {
      const index_t j = (o.chain && e == 0 && i + 1 < n) ? i + 1 : pick(rng);
      if (j == i) continue;
      const double w = -std::pow(u(rng), 3);
      ri.push_back(i), ci.push_back(j), v.push_back(w);
      ri.push_back(j), ci.push_back(i), v.push_back(w);
      rowsum[i] -= w, rowsum[j] -= w;
    }
  for (index_t i = 0; i < n; ++i)
    ri.push_back(i), ci.push_back(i), v.push_back(rowsum[i] + (i % o.excess_every == 0 ? o.excess : 0.0));
  return from_triplets(n, n, ri, ci, v, Duplicates::sum);
}

}  // namespace pamg::testing
