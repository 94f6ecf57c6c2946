#pragma once
// Krylov methods: BiCGSTAB (right-preconditioned, the main solver), CG, and the flexible
// methods FCG (truncated, Notay 2000) and restarted GCR, which stay exact for a variable
// preconditioner such as the K-cycle. Each fills a SolveReport: iterations, residual history and
// the reason it stopped; the final relative residual is recomputed from the returned x.
#include <cstddef>
#include <span>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/huge_vector.hpp"
#include "pamg/params.hpp"
#include "pamg/preconditioner.hpp"
#include "pamg/report.hpp"

namespace pamg {

// The work vectors of krylov_solve, kept between solves (pamg::Solver owns one beside its
// preconditioner): the first solve allocates them, later solves of the same size reuse them.
// A fresh vector costs its first touch, a page fault per page (per huge page: a wait on the
// kernel's compaction when memory is fragmented): at 10^6 rows that was 3.4 of BiCGSTAB's
// 24.4 fine SpMV-equivalents per iteration, paid again by every solve (docs/solver.md,
// "Memory reuse"). Vectors are handed out uninitialised (the methods write before they read).
class KrylovWorkspace {
 public:
  // Vector k with n entries; its contents are whatever the last user left.
  std::span<double> vector(std::size_t k, std::size_t n);
  std::size_t bytes() const;
  void release() { v_.clear(); }

 private:
  std::vector<detail::HugeBuffer<double>> v_;
};

// x holds the initial guess on entry. Fills report.iterations, residual_history, converged,
// reason, relative_residual and solve_seconds; leaves the setup fields alone. When the solve
// fails and its last iterate is worse than the initial guess (divergence, NaN), x is restored
// to the initial guess and relative_residual is that of the initial guess.
void krylov_solve(const CsrView& a, Preconditioner& m, std::span<const double> b,
                  std::span<double> x, const KrylovParams& p, SolveReport& report,
                  int verbosity = 0);
// The same with the work vectors taken from ws (a solve allocates none of its own).
void krylov_solve(const CsrView& a, Preconditioner& m, std::span<const double> b,
                  std::span<double> x, const KrylovParams& p, SolveReport& report,
                  int verbosity, KrylovWorkspace& ws);

}  // namespace pamg
