// Restarted flexible GCR (krylov_methods.hpp).
#include <vector>

#include "krylov_methods.hpp"
#include "pamg/error.hpp"
#include "pamg/vector_ops.hpp"

namespace pamg::detail {

using Span = std::span<double>;

// Restarted generalised conjugate residual, flexible: each preconditioned direction z_j and
// its image q_j = A z_j are orthogonalised against the previous q_i, then the residual norm is
// minimised along q_j.
void gcr(const CsrView& a, Preconditioner& m, std::span<const double> b, std::span<double> x,
         int restart, Monitor& mon, KrylovWorkspace& ws) {
  const std::size_t n = b.size();
  if (restart < 1) throw Error("GCR: restart must be >= 1");
  const Span r = ws.vector(kResidual, n);
  std::vector<Span> zs, qs;  // direction j in workspace vectors kMethod + 2j and kMethod + 2j + 1
  std::vector<double> qq;
  if (mon.record(norm2(r))) return;
  for (;;) {
    for (int j = 0; j < restart; ++j) {
      if (!mon.tick()) { mon.stop(StopReason::max_iterations); return; }
      if (static_cast<int>(zs.size()) <= j) {
        zs.push_back(ws.vector(kMethod + 2 * static_cast<std::size_t>(j), n));
        qs.push_back(ws.vector(kMethod + 2 * static_cast<std::size_t>(j) + 1, n));
        qq.push_back(0);
      }
      const Span z = zs[j], q = qs[j];
      m.apply(r, z);
      spmv(a, z, q);
      for (int i = 0; i < j; ++i) {  // modified Gram-Schmidt
        const double h = dot(qs[i], q) / qq[i];
        axpy(-h, qs[i], q);
        axpy(-h, zs[i], z);
      }
      qq[j] = dot(q, q);
      if (!finite(qq[j])) { mon.stop(StopReason::not_finite); return; }
      if (qq[j] == 0) { mon.stop(StopReason::breakdown); return; }
      const double alpha = dot(q, r) / qq[j];
      double dx[2];
      axpy2_norms(alpha, z, 0.0, z, x, dx);
      axpy(-alpha, q, r);
      if (mon.record(norm2(r)) || mon.moved(dx)) return;
    }
  }
}


}  // namespace pamg::detail
