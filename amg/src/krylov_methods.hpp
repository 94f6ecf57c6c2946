#pragma once
// The Krylov methods behind krylov_solve (krylov.cpp), one file each: BiCGSTAB
// (krylov_bicgstab.cpp), CG and FCG (krylov_cg.cpp), GCR (krylov_gcr.cpp). Each starts from the
// x it is given, takes its vectors from the workspace (slots below) and stops through the
// Monitor; krylov_solve checks the true residual afterwards and restarts or restores x.
#include <cstddef>
#include <span>

#include "krylov_monitor.hpp"
#include "pamg/csr.hpp"
#include "pamg/krylov.hpp"
#include "pamg/preconditioner.hpp"

namespace pamg::detail {

// The workspace's vectors: kResidual is the residual of krylov_solve and of the method: it
// holds b - A x for the x given when the method is called (krylov_solve computes it there for
// its own checks, so the method does not compute it again: one fine SpMV less per solve and
// per restart), kInitial the saved initial guess, the method's own from kMethod on.
inline constexpr std::size_t kResidual = 0, kInitial = 1, kMethod = 2;

// Right-preconditioned BiCGSTAB (van der Vorst 1992) with the Sleijpen-van der Vorst omega.
void bicgstab(const CsrView& a, Preconditioner& m, std::span<const double> b, std::span<double> x,
              Monitor& mon, KrylovWorkspace& ws);
// Preconditioned CG: a symmetric positive definite A and a linear symmetric preconditioner.
void cg(const CsrView& a, Preconditioner& m, std::span<const double> b, std::span<double> x,
        Monitor& mon, KrylovWorkspace& ws);
// Flexible CG, FCG(1) (Notay 2000): exact for a variable preconditioner (the K-cycle).
void fcg(const CsrView& a, Preconditioner& m, std::span<const double> b, std::span<double> x,
         Monitor& mon, KrylovWorkspace& ws);
// Restarted flexible GCR; throws for restart < 1.
void gcr(const CsrView& a, Preconditioner& m, std::span<const double> b, std::span<double> x,
         int restart, Monitor& mon, KrylovWorkspace& ws);

}  // namespace pamg::detail
