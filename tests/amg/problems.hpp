#pragma once
// Matrices shared by several test files.
#include <random>
#include <vector>

#include "pamg/gallery.hpp"

namespace pamg::testing {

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
