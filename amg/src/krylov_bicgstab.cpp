// BiCGSTAB, pamg's main Krylov method (krylov_methods.hpp).
#include "krylov_methods.hpp"
#include "pamg/cycle_kernels.hpp"
#include "pamg/vector_ops.hpp"
#include "parallel.hpp"

namespace pamg::detail {
namespace {

using Span = std::span<double>;

// A fused vector loop, bitwise the sequence it replaces (the sums are taken chunk by chunk in
// the chunks of dots(), vector_ops.hpp), in one pass instead of three.
// y += a x; out = {(y, y), (w, y)} (BiCGSTAB's last update of r with ||r|| and the next rho).
void axpy_norm2_dot(double a, std::span<const double> x, std::span<double> y,
                    std::span<const double> w, double* out) {
  detail::chunked_sums(y.size(), kDotChunk, 2, out, [&](std::size_t lo, std::size_t hi, double* part) {
    double yy = 0.0, wy = 0.0;
    for (std::size_t i = lo; i < hi; ++i) y[i] += a * x[i];
    for (std::size_t i = lo; i < hi; ++i) yy += y[i] * y[i];
    for (std::size_t i = lo; i < hi; ++i) wy += w[i] * y[i];
    part[0] = yy;
    part[1] = wy;
  });
}
}  // namespace

// Right-preconditioned BiCGSTAB (van der Vorst 1992): x = x0 + M^{-1} u.
void bicgstab(const CsrView& a, Preconditioner& m, std::span<const double> b, std::span<double> x,
              Monitor& mon, KrylovWorkspace& ws) {
  const std::size_t n = b.size();
  const Span r = ws.vector(kResidual, n), rhat = ws.vector(kMethod, n), p = ws.vector(kMethod + 1, n),
             v = ws.vector(kMethod + 2, n), y = ws.vector(kMethod + 3, n),
             z = ws.vector(kMethod + 4, n), t = ws.vector(kMethod + 5, n);
  fill(p, 0.0);  // the first direction reads p and v (beta (p - omega v)); the rest is written first
  fill(v, 0.0);
  copy(r, rhat);
  if (mon.record(norm2(r))) return;
  double rho_old = 1, alpha = 1, omega = 1;
  double rho = dot(rhat, r);  // then summed in the last update of r of each iteration
  while (mon.tick()) {
    if (!finite(rho)) { mon.stop(StopReason::not_finite); return; }
    if (rho == 0) { mon.stop(StopReason::breakdown_rho); return; }
    const double beta = (rho / rho_old) * (alpha / omega);
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
    for (std::size_t i = 0; i < n; ++i) p[i] = r[i] + beta * (p[i] - omega * v[i]);
    m.apply(p, y);
    double rv;  // v = A y and (r^, v) in one pass (bitwise spmv then dot)
    spmv_dots(a, {}, y, v, {{rhat, v}}, &rv);
    if (!finite(rv)) { mon.stop(StopReason::not_finite); return; }
    if (rv == 0) { mon.stop(StopReason::breakdown_rho); return; }
    alpha = rho / rv;
    const double s_norm = std::sqrt(axpy_norm2(-alpha, v, r));  // r is now s
    if (mon.converged(s_norm)) {  // converged on the half step
      axpy(alpha, y, x);
      mon.record(s_norm);
      return;
    }
    m.apply(r, z);
    double tdots[2];  // t = A z and its inner products in one pass
    spmv_dots(a, {}, z, t, {{t, t}, {t, r}}, tdots);
    const double tt = tdots[0], ts = tdots[1];
    if (!finite(tt) || tt == 0) {  // keep the half step, which is still a valid iterate
      axpy(alpha, y, x);
      mon.stop(finite(tt) ? StopReason::breakdown_omega : StopReason::not_finite);
      return;
    }
    omega = ts / tt;
    // Sleijpen & van der Vorst (1995): when t and s are nearly orthogonal the minimal-residual
    // omega is tiny and the iteration stalls; enlarging it to keep |cos(t, s)| >= 0.7 avoids
    // the long plateaus that a variable (K-cycle) preconditioner otherwise provokes.
    const double cosine = ts / (std::sqrt(tt) * s_norm);
    constexpr double kappa = 0.7;
    if (std::abs(cosine) < kappa && cosine != 0) omega *= kappa / std::abs(cosine);
    double dx[2];
    axpy2_norms(alpha, y, omega, z, x, dx);
    double rr[2];  // ||r||^2 and the next rho = (r^, r), with r = s - omega t
    axpy_norm2_dot(-omega, t, r, rhat, rr);
    if (mon.record(std::sqrt(rr[0]))) return;
    if (omega == 0) { mon.stop(StopReason::breakdown_omega); return; }
    if (mon.moved(dx)) return;
    rho_old = rho;
    rho = rr[1];
  }
  mon.stop(StopReason::max_iterations);
}

}  // namespace pamg::detail
