#include "pamg/vector_ops.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "pamg/error.hpp"
#include "pamg/preconditioner.hpp"
#include "parallel.hpp"

namespace pamg {
namespace {
// Reductions are summed chunk by chunk in a fixed order: the chunk size, not the thread count,
// decides the rounding, so 1 and 2 threads give bitwise the same result.
constexpr std::size_t kChunk = kDotChunk;
}  // namespace

void dots(std::initializer_list<DotPair> pairs, double* out) {
  constexpr std::size_t kMaxPairs = 8;
  const std::size_t np = pairs.size();
  if (np == 0) return;
  if (np > kMaxPairs) throw Error("dots: at most 8 pairs");
  const DotPair* pr = pairs.begin();
  detail::chunked_sums(pr[0].x.size(), kChunk, np, out, [&](std::size_t b, std::size_t e, double* part) {
    for (std::size_t p = 0; p < np; ++p) {
      const double* x = pr[p].x.data();
      const double* y = pr[p].y.data();
      double s = 0.0;
      for (std::size_t i = b; i < e; ++i) s += x[i] * y[i];
      part[p] = s;
    }
  });
}

double dot(std::span<const double> x, std::span<const double> y) {
  double out;
  dots({{x, y}}, &out);
  return out;
}

double norm2(std::span<const double> x) { return std::sqrt(dot(x, x)); }

void axpy(double a, std::span<const double> x, std::span<double> y) {
  const std::size_t n = x.size();
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
  for (std::size_t i = 0; i < n; ++i) y[i] += a * x[i];
}

double axpy_norm2(double a, std::span<const double> x, std::span<double> y) {
  double out;
  detail::chunked_sums(x.size(), kChunk, 1, &out, [&](std::size_t b, std::size_t e, double* part) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      y[i] += a * x[i];
      s += y[i] * y[i];
    }
    part[0] = s;
  });
  return out;
}

double xpay_norm2(std::span<const double> x, double a, std::span<const double> y,
                  std::span<double> z) {
  double out;
  detail::chunked_sums(z.size(), kChunk, 1, &out, [&](std::size_t b, std::size_t e, double* part) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      z[i] = x[i] + a * y[i];
      s += z[i] * z[i];
    }
    part[0] = s;
  });
  return out;
}

void axpy2(double a, std::span<const double> x1, double b, std::span<const double> x2,
           std::span<double> y) {
  const std::size_t n = y.size();
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
  for (std::size_t i = 0; i < n; ++i) y[i] += a * x1[i] + b * x2[i];
}

void axpy2_norms(double a, std::span<const double> x1, double b, std::span<const double> x2,
                 std::span<double> y, double* out) {
  detail::chunked_sums(y.size(), kChunk, 2, out, [&](std::size_t lo, std::size_t hi, double* part) {
    double du = 0.0, yy = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
      const double d = a * x1[i] + b * x2[i];
      y[i] += d;
      du += d * d;
      yy += y[i] * y[i];
    }
    part[0] = du;
    part[1] = yy;
  });
}

void copy(std::span<const double> x, std::span<double> y) {
  const std::size_t n = x.size();
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
  for (std::size_t i = 0; i < n; ++i) y[i] = x[i];
}

void fill(std::span<double> x, double value) {
  const std::size_t n = x.size();
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
  for (std::size_t i = 0; i < n; ++i) x[i] = value;
}

bool all_finite(std::span<const double> x) {
  bool ok = true;
  const std::size_t n = x.size();
#pragma omp parallel for schedule(static) reduction(&& : ok) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
  for (std::size_t i = 0; i < n; ++i) ok = ok && std::isfinite(x[i]);
  return ok;
}

void IdentityPreconditioner::apply(std::span<const double> r, std::span<double> z) { copy(r, z); }

}  // namespace pamg
