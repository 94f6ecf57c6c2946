#pragma once
// One interface for interchangeable linear solvers, chosen by name: ours ("pa-amg", "none",
// "direct") and, when built with hypre, "boomeramg" (BoomerAMG-preconditioned BiCGSTAB with the
// settings of a fair comparison: HMIS, ext+i, Pmax 4, hybrid symmetric Gauss-Seidel, one V-cycle)
// and "boomeramg-default" (hypre's own defaults). Benchmarks and applications use this alone.
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/params.hpp"
#include "pamg/report.hpp"

namespace pamg {

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string_view name() const = 0;
  // Setup for A (the report of the next solve carries its seconds).
  virtual void setup(const CsrView& a) = 0;
  // The same, taking A over: a backend that keeps a copy of A keeps this one instead, so a
  // caller that does not need A back holds one matrix less. The default copies and frees it.
  virtual void setup(CsrMatrix&& a) {
    const CsrMatrix owned = std::move(a);
    setup(owned.view());
  }
  // Setup for a matrix whose rows continue those of the last setup's matrix, some renumbered,
  // added or removed (time stepping): old_row[i] = the row of the last matrix that row i
  // continues, or -1 for a new row. With Params::reuse.enabled, PA-AMG carries its aggregates
  // over and recomputes only the coarse values (Hierarchy::remap), and sets up afresh when the
  // rules of ReuseParams say so; SolveReport::setup_reused tells which happened. Everywhere
  // else (and before any setup) this is setup(a). Throws pamg::Error for a bad map when it
  // carries aggregates over (a map of the wrong length, entries out of range or repeated).
  virtual void update(const CsrView& a, std::span<const index_t> old_row) {
    (void)old_row;
    setup(a);
  }
  // The same, taking A over (as setup(CsrMatrix&&)): PA-AMG's hierarchy keeps this matrix as its
  // finest level instead of copying it, and checks it in the pass that makes the new values
  // (Solver::remap(CsrMatrix&&)). The default updates from a view and frees it.
  virtual void update(CsrMatrix&& a, std::span<const index_t> old_row) {
    const CsrMatrix owned = std::move(a);
    update(owned.view(), old_row);
  }
  // Solves with the tolerance, iteration cap and method of the params given at creation;
  // x holds the initial guess. report.relative_residual is recomputed from x.
  virtual SolveReport solve(std::span<const double> b, std::span<double> x) = 0;
};

// Throws pamg::Error naming the known backends when the name is not one of them.
std::unique_ptr<Backend> make_backend(std::string_view name, const Params& params = {});
std::vector<std::string> backend_names();

}  // namespace pamg
