// CG and its flexible variant FCG(1) (krylov_methods.hpp).
#include "krylov_methods.hpp"
#include "pamg/vector_ops.hpp"
#include "parallel.hpp"
#include "row_dot.hpp"

namespace pamg::detail {
namespace {

using Span = std::span<double>;

// FCG's new direction p = z + beta p and its image q = A z + beta q, with A z made row by row
// in the same pass (no stored A z: one vector fewer to fault in and one pass fewer over it);
// out = {(p, q), (p, r)}, the next iteration's inner products. Bitwise the sequence it replaced
// (spmv_dots' A z into a vector, then this loop reading it): each row's product is the same
// row_sum, the sums are taken chunk by chunk in the chunks of dots() (vector_ops.hpp), each
// in its own loop as before.
template <RowForm Form>
void fcg_product_directions_rows(const CsrView& a, double beta, std::span<const double> z,
                                 std::span<const double> r, std::span<double> p,
                                 std::span<double> q, double* out, offset_t row_lo) {
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  const double* val = a.val.data();
  const double* zp = z.data();
  detail::chunked_sums(p.size(), kDotChunk, 2, out, [&](std::size_t lo, std::size_t hi, double* part) {
    for (std::size_t i = lo; i < hi; ++i) {
      const double az = row_sum_as<false, Form>(0.0, val, col, zp, rp[i], rp[i + 1], row_lo);
      p[i] = zp[i] + beta * p[i];
      q[i] = az + beta * q[i];
    }
    double pq = 0.0, pr = 0.0;
    for (std::size_t i = lo; i < hi; ++i) pq += p[i] * q[i];
    for (std::size_t i = lo; i < hi; ++i) pr += p[i] * r[i];
    part[0] = pq;
    part[1] = pr;
  });
}

// The rows' ends in the form row_plan chooses (row_dot.hpp).
void fcg_product_directions(const CsrView& a, double beta, std::span<const double> z,
                            std::span<const double> r, std::span<double> p, std::span<double> q,
                            double* out) {
  const RowPlan plan = row_plan(a.row_ptr.data(), a.rows);
  with_row_form(plan, [&](auto form) {
    fcg_product_directions_rows<decltype(form)::value>(a, beta, z, r, p, q, out, plan.lo);
  });
}

}  // namespace

// Preconditioned conjugate gradients: needs a symmetric positive definite A and a linear
// symmetric preconditioner (use FCG with the K-cycle).
void cg(const CsrView& a, Preconditioner& m, std::span<const double> b, std::span<double> x,
        Monitor& mon, KrylovWorkspace& ws) {
  const std::size_t n = b.size();
  const Span r = ws.vector(kResidual, n), z = ws.vector(kMethod, n), p = ws.vector(kMethod + 1, n),
             q = ws.vector(kMethod + 2, n);
  if (mon.record(norm2(r))) return;
  m.apply(r, z);
  copy(z, p);
  double rz = dot(r, z);
  while (mon.tick()) {
    spmv(a, p, q);
    const double pq = dot(p, q);
    if (!finite(pq)) { mon.stop(StopReason::not_finite); return; }
    if (pq <= 0) { mon.stop(StopReason::breakdown); return; }
    const double alpha = rz / pq;
    double dx[2];
    axpy2_norms(alpha, p, 0.0, p, x, dx);
    axpy(-alpha, q, r);
    if (mon.record(norm2(r)) || mon.moved(dx)) return;
    m.apply(r, z);
    const double rz_new = dot(r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp parallel for schedule(static) if (static_cast<std::ptrdiff_t>(n) > detail::kParallelEntries)
    for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
  }
  mon.stop(StopReason::max_iterations);
}

// Flexible CG truncated to one direction (Notay 2000, FCG(1)): the new direction is made
// A-orthogonal to the previous one explicitly, which keeps it exact for a variable
// preconditioner such as the K-cycle.
void fcg(const CsrView& a, Preconditioner& m, std::span<const double> b, std::span<double> x,
         Monitor& mon, KrylovWorkspace& ws) {
  const std::size_t n = b.size();
  const Span r = ws.vector(kResidual, n), z = ws.vector(kMethod, n), p = ws.vector(kMethod + 1, n),
             q = ws.vector(kMethod + 2, n);
  if (mon.record(norm2(r))) return;
  m.apply(r, p);
  spmv(a, p, q);
  double d[2];  // (p, q), (p, r): summed in the update of the directions after the first
  dots({{p, q}, {p, r}}, d);
  while (mon.tick()) {
    const double pq = d[0];
    if (!finite(pq)) { mon.stop(StopReason::not_finite); return; }
    if (pq <= 0) { mon.stop(StopReason::breakdown); return; }
    const double alpha = d[1] / pq;
    double dx[2];
    axpy2_norms(alpha, p, 0.0, p, x, dx);
    if (mon.record(std::sqrt(axpy_norm2(-alpha, q, r))) || mon.moved(dx)) return;
    m.apply(r, z);
    // (z, q) first (beta needs it before the directions change), then A z with the new
    // directions in one pass.
    const double zq = dot(z, q);
    fcg_product_directions(a, -zq / pq, z, r, p, q, d);
  }
  mon.stop(StopReason::max_iterations);
}

}  // namespace pamg::detail
