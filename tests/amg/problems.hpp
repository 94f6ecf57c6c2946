#pragma once
// Matrices shared by several test files.
#include <cmath>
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

// Uniform entries in (-1, 1), reproducible from the seed.
inline std::vector<double> random_vector(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(n);
  for (auto& x : v) x = u(rng);
  return v;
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

}  // namespace pamg::testing
