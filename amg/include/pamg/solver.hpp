#pragma once
// pamg::Solver: the facade. Setup (hierarchy or factorisation) in the constructor, then any
// number of solves; refresh() for a new matrix of the same size in time stepping.
//
//   pamg::CsrView a{n, n, row_ptr, col, val};
//   pamg::Solver solver(a);                  // PA-AMG K-cycle + BiCGSTAB, tolerance 1e-8
//   pamg::SolveReport r = solver.solve(b, x);
//   if (!r.converged) std::cerr << r.summary() << '\n';
#include <memory>
#include <span>

#include "pamg/csr.hpp"
#include "pamg/params.hpp"
#include "pamg/preconditioner.hpp"
#include "pamg/report.hpp"

namespace pamg {

class Hierarchy;
class DirectSolver;

class Solver {
 public:
  // Validates A (square, well-formed, finite, positive diagonal) and builds the preconditioner.
  // The matrix is copied: the caller's arrays may go away after the constructor returns.
  explicit Solver(const CsrView& a, const Params& params = {});
  // Takes the matrix over instead (pamg::Solver s(std::move(a))): the caller pays for no copy
  // of its own and the solver makes none: the direct and unpreconditioned solvers keep this
  // matrix, PA-AMG's hierarchy takes it as its finest level (matrix() views the same arrays).
  explicit Solver(CsrMatrix&& a, const Params& params = {});
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;

  // New values (same size): keeps the aggregates, recomputes the coarse matrices.
  void refresh(const CsrView& a);
  // A matrix whose rows continue those of the last setup with some renumbered, added or removed
  // (old_row[i]: the row that row i continues, or -1; Hierarchy::remap): PA-AMG carries its
  // aggregates over and recomputes the coarse matrices. Returns false when it had to build a
  // new preconditioner instead (no hierarchy, or the carried aggregates lost a coarse diagonal).
  // Throws pamg::Error for a bad map or matrix.
  bool remap(const CsrView& a, std::span<const index_t> old_row);
  // The same, taking the matrix over (solver.remap(std::move(a), old_row)): the hierarchy makes
  // no copy of it and, when the symmetry is given and the rows are the old ones in order, checks
  // it in the pass that makes the new values (Hierarchy::remap) instead of a pass of its own.
  // A new setup, when there is one, takes it over too (as the constructor above). A remap
  // refused for a bad map or matrix leaves A as it came.
  bool remap(CsrMatrix&& a, std::span<const index_t> old_row);
  // Solves A x = b; x holds the initial guess on entry. Throws pamg::Error on wrong sizes or
  // non-finite input; a solve that does not converge returns a report that says why.
  SolveReport solve(std::span<const double> b, std::span<double> x);

  const Params& params() const;
  // The Krylov settings (tolerance, iteration cap, method, verbosity) may change between solves;
  // changing the hierarchy or cycle settings here has no effect until the next constructor.
  Params& mutable_params();
  const HierarchyInfo& hierarchy_info() const;  // one level when there is no hierarchy
  double setup_seconds() const;                 // of the last constructor, refresh or remap
  Preconditioner& preconditioner();
  // The caller's matrix (not the equilibrated one the preconditioner was built from).
  CsrView matrix() const;
  // The equilibration applied by the constructor: none, symmetric or rows (never automatic).
  Equilibration equilibration() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pamg
