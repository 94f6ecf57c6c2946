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
  const std::size_t n = pr[0].x.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  thread_local std::vector<double> partial;
  partial.assign(std::max<std::size_t>(chunks, 1) * np, 0.0);
  double* part = partial.data();
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t b = c * kChunk, e = std::min(n, b + kChunk);
    for (std::size_t p = 0; p < np; ++p) {
      const double* x = pr[p].x.data();
      const double* y = pr[p].y.data();
      double s = 0.0;
      for (std::size_t i = b; i < e; ++i) s += x[i] * y[i];
      part[c * np + p] = s;
    }
  }
  for (std::size_t p = 0; p < np; ++p) {
    double s = 0.0;
    for (std::size_t c = 0; c < chunks; ++c) s += part[c * np + p];
    out[p] = s;
  }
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
  const std::size_t n = x.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  thread_local std::vector<double> partial;
  partial.assign(std::max<std::size_t>(chunks, 1), 0.0);
  double* part = partial.data();
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t b = c * kChunk, e = std::min(n, b + kChunk);
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      y[i] += a * x[i];
      s += y[i] * y[i];
    }
    part[c] = s;
  }
  double s = 0.0;
  for (std::size_t c = 0; c < chunks; ++c) s += part[c];
  return s;
}

double xpay_norm2(std::span<const double> x, double a, std::span<const double> y,
                  std::span<double> z) {
  const std::size_t n = z.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  thread_local std::vector<double> partial;
  partial.assign(std::max<std::size_t>(chunks, 1), 0.0);
  double* part = partial.data();
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t b = c * kChunk, e = std::min(n, b + kChunk);
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      z[i] = x[i] + a * y[i];
      s += z[i] * z[i];
    }
    part[c] = s;
  }
  double s = 0.0;
  for (std::size_t c = 0; c < chunks; ++c) s += part[c];
  return s;
}

void axpy2(double a, std::span<const double> x1, double b, std::span<const double> x2,
           std::span<double> y) {
  const std::size_t n = y.size();
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
  for (std::size_t i = 0; i < n; ++i) y[i] += a * x1[i] + b * x2[i];
}

void axpy2_norms(double a, std::span<const double> x1, double b, std::span<const double> x2,
                 std::span<double> y, double* out) {
  const std::size_t n = y.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  thread_local std::vector<double> partial;
  partial.assign(std::max<std::size_t>(chunks, 1) * 2, 0.0);
  double* part = partial.data();
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t lo = c * kChunk, hi = std::min(n, lo + kChunk);
    double du = 0.0, yy = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
      const double d = a * x1[i] + b * x2[i];
      y[i] += d;
      du += d * d;
      yy += y[i] * y[i];
    }
    part[2 * c] = du;
    part[2 * c + 1] = yy;
  }
  out[0] = out[1] = 0.0;
  for (std::size_t c = 0; c < chunks; ++c) {
    out[0] += part[2 * c];
    out[1] += part[2 * c + 1];
  }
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
