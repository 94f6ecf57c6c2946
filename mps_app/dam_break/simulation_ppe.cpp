// The pressure Poisson equation of a dam-break step: assembly at r*, the source, the backend's
// setup (full, or carried over from the last step through the particles' identities) and solve,
// the direct fallback, and the pressures back onto the particles.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "dam_break/simulation.hpp"
#include "dam_break/step_helpers.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/assembly.hpp"
#include "pamg/particles/mps.hpp"
#include "pamg/particles/mps_dynamics.hpp"

namespace pamg::mps::dam_break {

namespace pp = pamg::particles;
using pp::Role;

using detail::Clock;
using detail::since;
using detail::stop;

void Simulation::setup_ppe(pp::LinearSystem& s, StepInfo& info) {
  const auto rows = static_cast<index_t>(s.particle_of.size());
  std::vector<std::size_t> id_of_row(static_cast<std::size_t>(rows));
  for (index_t r = 0; r < rows; ++r) {
    const long long id = id_[s.particle_of[r]];
    if (id < 0 || id >= static_cast<long long>(id_.size()))
      stop("step ", steps_ + 1, ": particle id ", id, " is outside 0..", id_.size() - 1);
    id_of_row[r] = static_cast<std::size_t>(id);
  }
  if (row_of_id_.size() == id_.size()) {
    // Row r continues the row its particle had at the last setup (-1: it was not in the
    // system then, e.g. it was at the free surface); the ids survive the reorderings.
    std::vector<index_t> old_row(static_cast<std::size_t>(rows));
    int kept = 0;
    for (index_t r = 0; r < rows; ++r) {
      old_row[r] = row_of_id_[id_of_row[r]];
      kept += old_row[r] >= 0;
    }
    info.ppe_rows_changed = (rows - kept) + (last_ppe_rows_ - kept);
    // Handed over: the solver keeps the freshly assembled matrix as its finest level (no copy)
    // and checks it in the pass that makes the coarse values; s.a is empty afterwards.
    if (scene_.reuse && !ppe_full_setup_next_)
      backend_->update(std::move(s.a), old_row);
    else
      backend_->setup(s.a.view());
  } else {
    backend_->setup(s.a.view());
  }
  ppe_full_setup_next_ = false;
  row_of_id_.assign(id_.size(), -1);
  for (index_t r = 0; r < rows; ++r) row_of_id_[id_of_row[r]] = r;
  last_ppe_rows_ = rows;
}

void Simulation::solve_ppe(std::span<const Vec2> x, std::span<const Vec2> u,
                           std::span<const pp::Kind> kind, const std::vector<Role>& roles,
                           std::span<const index_t> image_of, std::span<const double> image_constant,
                           double dt, StepInfo& info) {
  const auto n = static_cast<index_t>(x.size());
  auto& p = set_.pressure;
  const double rho = scene_.density, n0 = p_density_.n0;
  auto ts = Clock::now();
  // The free-surface values: 0, or with mirror walls and surface_pressure = half_spacing the
  // step's surface_value_ (the fluid particles come first in x).
  std::vector<double> dirichlet(static_cast<std::size_t>(n), 0.0);
  std::copy(surface_value_.begin(), surface_value_.end(), dirichlet.begin());
  pp::AssemblyOptions opt;
  opt.image_of = image_of;
  auto assemble = [&] {
    return pp::assemble_mps_laplacian<2>(x, nbr_, p_laplacian_, roles, dirichlet, opt);
  };
  pp::LinearSystem s = assemble();
  const auto rows = static_cast<index_t>(s.rhs.size());
  const long long nonzeros = s.a.nnz();  // s.a may be handed over to the backend (setup_ppe)
  if (!image_constant.empty()) {
    // An image's value is its source's plus b_j: -sum c_ij (p_s + b_j - p_i) moves
    // sum c_ij b_j to the right-hand side.
    const auto c = pp::mps_laplacian_coefficients<2>(x, nbr_, p_laplacian_);
    for (index_t r = 0; r < rows; ++r) {
      const index_t i = s.particle_of[r];
      for (offset_t q = nbr_.row_ptr[i]; q < nbr_.row_ptr[i + 1]; ++q) {
        const auto j = static_cast<std::size_t>(nbr_.col[static_cast<std::size_t>(q)]);
        if (roles[j] == Role::image) s.rhs[r] += c[static_cast<std::size_t>(q)] * image_constant[j];
      }
    }
  }
  if (scene_.source == Source::density) {
    // -lap P = relax (rho/dt^2)(n* - n0)/n0 (Koshizuka & Oka 1996, relaxed as in common codes).
    const double f = scene_.source_relaxation * rho / (dt * dt * n0);
    for (index_t r = 0; r < rows; ++r) s.rhs[r] += f * (n_[s.particle_of[r]] - n0);
  } else {
    // Mixed source: -lap P = -(1 - gamma)(rho/dt) div u* + gamma (rho/dt^2)(n* - n0)/n0.
    std::vector<double> div(static_cast<std::size_t>(n));
    pp::mps_divergence<2>(x, u, kind, nbr_, p_gradient_, div);
    const double gm = scene_.mixed_gamma;
    for (index_t r = 0; r < rows; ++r) {
      const index_t i = s.particle_of[r];
      s.rhs[r] += -(1.0 - gm) * rho / dt * div[i] + gm * rho / (dt * dt * n0) * (n_[i] - n0);
    }
  }
  info.assembly_seconds += since(ts);
  info.ppe_rows = rows;

  std::vector<double> sol = s.gather(p);  // the last pressure: a close first guess
  auto solve_with = [&](Backend& b, std::vector<double>& xs) {
    if (&b == backend_.get()) {
      setup_ppe(s, info);
    } else {
      // The direct fallback after a failed solve: the matrix again when it was handed over
      // (the same assembly, so the same matrix; only on this rare path).
      if (s.a.row_ptr.empty()) s.a = assemble().a;
      b.setup(s.a.view());
    }
    const SolveReport rep = b.solve(s.rhs, xs);
    if (&b == backend_.get()) info.ppe_setup_reused = rep.setup_reused;
    info.ppe_seconds += rep.setup_seconds + rep.solve_seconds;
    info.ppe_setup_seconds += rep.setup_seconds;
    info.ppe_cpu_seconds += rep.setup_cpu_seconds + rep.solve_cpu_seconds;
    info.ppe_setup_cpu_seconds += rep.setup_cpu_seconds;
    info.ppe_iterations += rep.iterations;
    info.ppe_residual = rep.relative_residual;
    info.ppe_memory_bytes = rep.hierarchy.memory_bytes;
    info.ppe_nonzeros = nonzeros;
    return rep;
  };
  SolveReport rep = solve_with(*backend_, sol);
  info.ppe_converged = rep.converged;
  if (!rep.converged && scene_.on_failure != OnPpeFailure::accept) {
    const std::string why = "step " + std::to_string(steps_ + 1) + " (t = " + std::to_string(t_) +
                            " s): the PPE solve with " + scene_.solver + " stopped after " +
                            std::to_string(rep.iterations) + " iterations (" +
                            std::string(to_string(rep.reason)) + ", relative residual " +
                            std::to_string(rep.relative_residual) + ")";
    if (scene_.on_failure == OnPpeFailure::stop) stop(why);
    // Documented fallback: the same system again with the sparse direct solver.
    if (!fallback_) fallback_ = make_backend("direct");
    sol = s.gather(p);
    rep = solve_with(*fallback_, sol);
    info.ppe_fallback = true;
    if (!rep.converged) stop(why, "; the direct fallback failed too");
  }
  for (double& v : sol)
    if (!std::isfinite(v)) stop("step ", steps_ + 1, ": unstable: the PPE returned NaN or Inf");
  // Free-surface particles P = 0 (or their surface_value_), dummies 0; negative pressures
  // clamped (Koshizuka & Oka 1996).
  std::fill(p.begin(), p.end(), 0.0);
  std::copy(surface_value_.begin(), surface_value_.end(), p.begin());
  s.scatter(sol, p);
  if (scene_.clamp_negative_pressure)
    for (double& v : p) v = std::max(v, 0.0);
}

}  // namespace pamg::mps::dam_break
