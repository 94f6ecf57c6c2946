// Fuzzes the CSR validation and the whole solver through the C API (pamg/pamg.h) with arbitrary
// arrays: row pointers that decrease or overrun, columns out of range or repeated, any double
// (NaN, Inf, 1e±300, zero or negative diagonals) in the matrix, in b and in x0, any tolerance
// and iteration cap. The contract checked: pamg_solver_create returns NULL with a message or a
// solver; pamg_solver_solve returns 0, 1 or a negative code with a message; and a return of 0
// (converged) means the true residual recomputed here from the returned x meets the tolerance.
// The arrays themselves are always as long as the row pointer says (the C API cannot check
// the length of a caller's buffer), so any out-of-bounds access is the library's.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "pamg/pamg.h"

namespace {

double consume_value(FuzzedDataProvider& in) {
  // Mostly values a matrix or vector could hold; sometimes any bit pattern.
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: return in.ConsumeFloatingPoint<double>();  // any finite or not
    case 1: {
      const auto bits = in.ConsumeIntegral<std::uint64_t>();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
    case 2: return std::ldexp(in.ConsumeFloatingPointInRange<double>(-1.0, 1.0),
                              in.ConsumeIntegralInRange<int>(-1074, 1023));
    default: return in.ConsumeFloatingPointInRange<double>(-4.0, 4.0);
  }
}

[[noreturn]] void fail(const char* what, double a, double b) {
  std::fprintf(stderr, "fuzz_csr: %s (%.17g, %.17g)\n", what, a, b);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const int mode = in.ConsumeIntegralInRange<int>(0, 15);
  if (mode == 0) {
    // Sizes the C API must refuse before it reads row_ptr[n].
    const std::int64_t n = in.ConsumeBool() ? in.ConsumeIntegralInRange<std::int64_t>(
                                                  std::numeric_limits<std::int64_t>::min(), 0)
                                            : in.ConsumeIntegralInRange<std::int64_t>(
                                                  std::int64_t{1} << 31,
                                                  std::numeric_limits<std::int64_t>::max());
    const std::int64_t row_ptr[1] = {0};
    if (pamg_solver_create(n, row_ptr, nullptr, nullptr) != nullptr) std::abort();
    return 0;
  }
  const auto n = in.ConsumeIntegralInRange<std::int64_t>(1, 24);
  // Rows of a mostly well-formed matrix: a diagonal, a few neighbours.
  std::vector<std::int64_t> row_ptr(static_cast<std::size_t>(n) + 1, 0);
  std::vector<std::int32_t> col;
  std::vector<double> val;
  for (std::int64_t i = 0; i < n; ++i) {
    const int k = in.ConsumeIntegralInRange<int>(0, 5);
    for (int e = 0; e < k; ++e) {
      std::int32_t j;
      if (in.ConsumeIntegralInRange<int>(0, 15) == 0)
        j = in.ConsumeIntegral<std::int32_t>();  // anything, out of range included
      else
        j = static_cast<std::int32_t>(in.ConsumeIntegralInRange<std::int64_t>(0, n - 1));
      if (e == 0 && in.ConsumeIntegralInRange<int>(0, 3) != 0) j = static_cast<std::int32_t>(i);
      col.push_back(j);
      const double v = consume_value(in);
      val.push_back(j == i && in.ConsumeBool() ? std::abs(v) + k : v);
    }
    row_ptr[static_cast<std::size_t>(i) + 1] = static_cast<std::int64_t>(col.size());
  }
  // Sometimes sort each row (the valid case the solver runs on), sometimes corrupt row_ptr.
  if (in.ConsumeBool() && !col.empty())
    for (std::int64_t i = 0; i < n; ++i) {
      auto* b = col.data() + row_ptr[i];
      auto* e = col.data() + row_ptr[i + 1];
      // insertion sort of the row with its values
      for (auto* p = b + 1; p < e; ++p)
        for (auto* q = p; q > b && q[-1] > q[0]; --q) {
          std::swap(q[-1], q[0]);
          std::swap(val[q - col.data() - 1], val[q - col.data()]);
        }
    }
  if (in.ConsumeIntegralInRange<int>(0, 7) == 0 && n > 1) {
    // Any value in an interior row pointer (decreasing, negative, beyond nnz): the reads it
    // implies stay within [row_ptr[0], row_ptr[n]) only if the validation catches it first.
    const auto i = in.ConsumeIntegralInRange<std::int64_t>(1, n - 1);
    row_ptr[i] = in.ConsumeIntegral<std::int64_t>();
  }
  pamg_solver* s = pamg_solver_create(n, row_ptr.data(), col.data(), val.data());
  if (s == nullptr) {
    if (std::strlen(pamg_last_error()) == 0) std::abort();  // a refusal must say why
    return 0;
  }
  std::vector<double> b(static_cast<std::size_t>(n)), x(static_cast<std::size_t>(n));
  const bool zero_guess = in.ConsumeBool();
  for (auto& v : b) v = consume_value(in);
  for (auto& v : x) v = zero_guess ? 0.0 : consume_value(in);
  const double tol = in.ConsumeBool() ? consume_value(in)
                                      : std::pow(10.0, -in.ConsumeIntegralInRange<int>(1, 12));
  const int max_iter = in.ConsumeIntegralInRange<int>(-1, 60);
  const std::vector<double> x0 = x;
  int iterations = -1;
  double rel = -1.0;
  const int rc = pamg_solver_solve(s, b.data(), x.data(), tol, max_iter, &iterations, &rel);
  if (rc < 0 && std::strlen(pamg_last_error()) == 0) std::abort();
  if (rc > 1) std::abort();
  if (rc < 0 && x != x0) {
    // A refused solve must leave the caller's x alone (bitwise; NaN compares unequal).
    if (std::memcmp(x.data(), x0.data(), x.size() * sizeof(double)) != 0)
      fail("refused solve changed x", 0, 0);
  }
  if (rc == 0) {
    // Converged: check it on the true residual of the returned x, from the caller's arrays.
    // The residual of a product that cancels (|A||x| >> |b|) is itself only known to round-off
    // of |A||x|: that much is allowed on top of the tolerance (found on a 2x2 case with
    // a_01 = 2e103, where x was exact to the last bit and b - Ax was 0.7 ||b|| of noise).
    double rr = 0.0, bb = 0.0, roundoff = 0.0;
    for (std::int64_t i = 0; i < n; ++i) {
      double ax = 0.0, abs_ax = 0.0;
      for (std::int64_t k = row_ptr[i]; k < row_ptr[i + 1]; ++k) {
        ax += val[k] * x[col[k]];
        abs_ax += std::abs(val[k] * x[col[k]]);
      }
      const double r = b[i] - ax;
      rr += r * r;
      bb += b[i] * b[i];
      const double e = 8.0 * (row_ptr[i + 1] - row_ptr[i] + 1) * 2.2e-16 * abs_ax;
      roundoff += e * e;
    }
    for (double v : x)
      if (!std::isfinite(v)) fail("converged with a non-finite x", v, 0);
    if (std::isfinite(rr) && std::isfinite(bb) && bb > 0.0) {
      // Square roots first: with a subnormal ||b||^2 the quotient rr / bb overflows to inf while
      // the ratio of the norms is finite (found: ||b|| 2.7e-156, ||r|| 15, tolerance 2.7e234).
      const double norm_b = std::sqrt(bb);
      const double true_rel = std::sqrt(rr) / norm_b;
      const double allowed = 10.0 * tol + 1e-12 + std::sqrt(roundoff) / norm_b;
      if (!(true_rel <= allowed)) {
        // The whole case, to turn into a regression test.
        std::fprintf(stderr, "n %lld, max_iter %d, iterations %d, reported %.17g\nrow_ptr", (long long)n,
                     max_iter, iterations, rel);
        for (auto v : row_ptr) std::fprintf(stderr, " %lld", (long long)v);
        std::fprintf(stderr, "\ncol");
        for (std::int64_t k = 0; k < row_ptr[n]; ++k) std::fprintf(stderr, " %d", col[k]);
        std::fprintf(stderr, "\nval");
        for (std::int64_t k = 0; k < row_ptr[n]; ++k) std::fprintf(stderr, " %.17g", val[k]);
        std::fprintf(stderr, "\nb");
        for (double v : b) std::fprintf(stderr, " %.17g", v);
        std::fprintf(stderr, "\nx0");
        for (double v : x0) std::fprintf(stderr, " %.17g", v);
        std::fprintf(stderr, "\nx");
        for (double v : x) std::fprintf(stderr, " %.17g", v);
        std::fprintf(stderr, "\n");
        fail("converged but true residual > tol", true_rel, tol);
      }
    }
  }
  pamg_solver_destroy(s);
  return 0;
}
