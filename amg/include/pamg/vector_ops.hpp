#pragma once
// Vector kernels shared by the cycle and the Krylov methods. Reductions sum fixed chunks in a
// fixed order, so that results are bitwise identical whatever the number of threads.
#include <cstddef>
#include <initializer_list>
#include <span>

namespace pamg {

// The chunk of the reductions: the chunk size, not the thread count, decides the rounding.
// Fused kernels that end in inner products (cycle_kernels.hpp) sum in the same chunks.
inline constexpr std::size_t kDotChunk = 4096;

double dot(std::span<const double> x, std::span<const double> y);
// Several dot products in one pass over memory (and one parallel region): out[k] = x_k . y_k,
// bitwise equal to dot(x_k, y_k). At most 8 pairs.
struct DotPair {
  std::span<const double> x, y;
};
void dots(std::initializer_list<DotPair> pairs, double* out);
double norm2(std::span<const double> x);
void axpy(double a, std::span<const double> x, std::span<double> y);  // y += a x
// Fused forms that save a pass over memory in the Krylov loops:
// y += a x, returning ||y||^2 (summed in the fixed chunk order of dot);
double axpy_norm2(double a, std::span<const double> x, std::span<double> y);
// z = x + a y, returning ||z||^2: bitwise the loop followed by dot(z, z).
double xpay_norm2(std::span<const double> x, double a, std::span<const double> y,
                  std::span<double> z);
// y += a x1 + b x2.
void axpy2(double a, std::span<const double> x1, double b, std::span<const double> x2,
           std::span<double> y);
// y += a x1 + b x2, returning in out[0] ||a x1 + b x2||^2 (the update) and in out[1] ||y||^2
// after it: the stagnation test of the Krylov loops, at no extra pass over memory.
void axpy2_norms(double a, std::span<const double> x1, double b, std::span<const double> x2,
                 std::span<double> y, double* out);
void copy(std::span<const double> x, std::span<double> y);
void fill(std::span<double> x, double value);
bool all_finite(std::span<const double> x);

}  // namespace pamg
