#include "flow/projection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "flow/consistent_source.hpp"
#include "flow/implicit_operator.hpp"
#include "flow/ppe_rows.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/wall_guard.hpp"

namespace pamg::mps::flow {

namespace pp = pamg::particles;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void check_stabilisation(double pressure_keep, double pressure_stabilisation) {
  if (!(pressure_stabilisation >= 0.0 && pressure_stabilisation < 1e3))
    throw Error("flow: pressure_stabilisation must be in [0, 1000) (l0^2 / mu), got " +
                std::to_string(pressure_stabilisation));
  if (!(pressure_keep >= 0.0 && pressure_keep <= 1.0))
    throw Error("flow: pressure_keep must be in [0, 1], got " + std::to_string(pressure_keep));
}

}  // namespace

template <int D>
FlowSolver<D>::FlowSolver(const pp::Walls<D>& walls, const FlowParams<D>& params, std::vector<Vec<D>> x,
                          std::vector<Vec<D>> u)
    : mirrors_(walls, params.radius * params.spacing),
      params_(params),
      search_(params.radius * params.spacing) {
  if (!(params.spacing > 0.0)) throw Error("flow: spacing must be positive");
  if (!(params.dt > 0.0)) throw Error("flow: dt must be positive");
  if (!(params.rho > 0.0) || !(params.nu >= 0.0)) throw Error("flow: rho > 0 and nu >= 0 required");
  check_stabilisation(params.pressure_keep, params.pressure_stabilisation);
  if (!(params.pressure_keep_distance >= 0.0 && params.pressure_keep_distance <= 100.0))
    throw Error("flow: pressure_keep_distance must be in [0, 100] (l0), got " +
                std::to_string(params.pressure_keep_distance));
  if (params.pressure_force == PressureForce::conservative && params.free_surface)
    throw Error("flow: pressure_force conservative is for closed domains only (free_surface false)");
  mirrors_.set_line_of_sight(params.line_of_sight);
  reset_particles(std::move(x), std::move(u));
  if (!(params.density_relaxation >= 0.0 && params.density_relaxation <= 1.0))
    throw Error("flow: density_relaxation must be in [0, 1], got " + std::to_string(params.density_relaxation));
  lattice_moments<D>(params.spacing, params.radius * params.spacing, n0_, lambda0_);
  Params sp;
  sp.krylov.tolerance = params.tolerance;
  sp.cycle.fixed_coefficients = params.fixed_cycle_coefficients;
  viscous_solver_ = make_backend(params.backend, sp);
  ppe_solver_ = make_backend(params.backend, sp);
}

template <int D>
void FlowSolver<D>::set_stabilisation(double pressure_keep, double pressure_stabilisation) {
  check_stabilisation(pressure_keep, pressure_stabilisation);
  params_.pressure_keep = pressure_keep;
  params_.pressure_stabilisation = pressure_stabilisation;
}

template <int D>
FlowStepInfo FlowSolver<D>::step() {
  const auto t_step = Clock::now();
  FlowStepInfo info;
  const auto& P = params_;
  const double dt = P.dt, l0 = P.spacing, re = P.radius * l0;
  const auto n = static_cast<index_t>(x_.size());
  const auto un = static_cast<std::size_t>(n);
  const auto& walls = mirrors_.walls();

  // 1-2. Mirrors, visible neighbours, LSMPS coefficients.
  std::vector<pp::Mirror<D>> mirrors;
  mirrors_.generate(x_, mirrors);
  std::vector<Vec<D>> all;
  pp::NeighborList nbr;
  mirrors_.neighbors(x_, mirrors, search_, all, nbr);
  info.mirrors = static_cast<long long>(mirrors.size());
  std::vector<pp::Role> roles(all.size(), pp::Role::image);
  std::fill(roles.begin(), roles.begin() + n, pp::Role::unknown);
  pp::LsmpsParams lp;
  lp.re = re;
  lp.ill_conditioned = pp::IllConditioned::pseudo_inverse;  // a lone surface particle
  const auto c = pp::lsmps_coefficients<D>(all, nbr, lp, roles);
  // The pressure gradient of the predictor and the correction (FlowParams::pressure_force).
  const bool conservative_force = P.pressure_force == PressureForce::conservative;
  const bool made = conservative_x_ == x_ && conservative_.pair.size() == static_cast<std::size_t>(nbr.size());
  if (conservative_force && !made) {
    conservative_ = conservative_gradient<D>(nbr, all, n, c.gradient, re, l0);
    conservative_x_ = x_;
    info.conservative_iterations = conservative_.iterations;
  }
  const auto pressure_gradient = [&](std::span<const double> field, std::span<Vec<D>> out) {
    if (conservative_force)
      apply_conservative_gradient<D>(nbr, conservative_, n, field, out);
    else
      pp::lsmps_gradient<D>(nbr, c, field, out);
  };

  // Free surface: weight sum below beta n0; its outward normal from the neighbours' side.
  std::vector<Vec<D>> outward(un, Vec<D>::Zero());
  std::vector<double> number_density(un, 0.0);
  for (index_t i = 0; i < n; ++i) {
    double nd = 0.0;
    for (auto j : nbr.of(i)) {
      const Vec<D> r = all[static_cast<std::size_t>(i)] - all[static_cast<std::size_t>(j)];
      const double w = pp::lsmps_weight(r.norm(), re);
      nd += w;
      outward[static_cast<std::size_t>(i)] += w * r;
    }
    // A one-sided neighbourhood can give a Laplacian fit whose diagonal is not positive: that
    // particle is at the surface whatever its weight sum says.
    double diag = 0.0;
    for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) diag += c.laplacian[static_cast<std::size_t>(q)];
    number_density[static_cast<std::size_t>(i)] = nd;
    surface_[static_cast<std::size_t>(i)] = P.free_surface && (nd < P.surface_beta * n0_ || !(diag > 0.0));
    info.surface += surface_[static_cast<std::size_t>(i)];
  }

  // Rows whose Laplacian has no positive diagonal get the MPS row in both solves (ppe_rows.hpp).
  std::vector<std::uint8_t> fixed(un, 0);
  for (std::size_t i = 0; i < un; ++i) fixed[i] = surface_[i] || (!outlet_.empty() && outlet_[i]);
  std::vector<AffineImage> neumann(mirrors.size());
  for (std::size_t m = 0; m < mirrors.size(); ++m) neumann[m] = {mirrors[m].source, 1.0};
  std::vector<double> lap = c.laplacian;
  guarded_ = guard_ppe_rows<D>(nbr, lap, n, neumann, fixed, all, re, n0_, lambda0_, P.ppe_guard, dt * P.nu,
                             P.ppe_guard_ratio);
  info.guarded = static_cast<long long>(guarded_.size());

  // 3. Implicit viscosity with the wall's velocity on the mirrors.
  const auto t_visc = Clock::now();
  std::vector<Vec<D>> uw(mirrors.size());
  for (std::size_t k = 0; k < mirrors.size(); ++k)
    uw[k] = walls.motion(mirrors[k].body).velocity_at(mirrors[k].wall_point);
  std::vector<Vec<D>> ustar = u_;
  // Incremental: the last pressure's gradient (mirrors as in step 5) goes into the predictor.
  std::vector<Vec<D>> gradp_old;
  std::vector<double> mirror_constant;  // p^n's mirror value minus its source's (consistent_increment)
  std::vector<double> pn_all;  // p^n with its mirrors (the stabilising source)
  if (P.incremental) {
    std::vector<double> pall(all.size());
    std::copy(p_.begin(), p_.end(), pall.begin());
    pp::mirror_pressures<D>(mirrors, x_, p_, P.rho, P.gravity, std::span<double>(pall).subspan(un));
    if (P.wall_pressure == WallPressure::viscous && P.nu > 0.0 && P.wall_bc == pp::VelocityBc::no_slip) {
      // p^n's mirrors with the no-slip wall's viscous term from u^n (as the plain PPE's, step 4):
      // with p_m = p_s the steady state's pressure next to a plate drifts (docs/tank.md).
      std::vector<Vec<D>> um_old(mirrors.size());
      pp::mirror_velocities<D>(walls, mirrors, u_, P.wall_bc, um_old);
      const auto gv = viscous_wall_gradient<D>(nbr, c, mirrors, u_, um_old, P.rho * P.nu);
      for (std::size_t m = 0; m < mirrors.size(); ++m) {
        const auto s = static_cast<std::size_t>(mirrors[m].source);
        pall[un + m] += gv[s].dot(mirrors[m].position - x_[s]);
      }
    }
    if (P.consistent_increment) {
      mirror_constant.resize(mirrors.size());
      for (std::size_t m = 0; m < mirrors.size(); ++m)
        mirror_constant[m] = pall[un + m] - p_[static_cast<std::size_t>(mirrors[m].source)];
    }
    gradp_old.assign(all.size(), Vec<D>::Zero());
    pressure_gradient(pall, gradp_old);
    if (P.pressure_stabilisation > 0.0) pn_all = pall;
    keep_ = flow::pressure_keep_field<D>(walls, mirrors, x_, P.pressure_keep_rows, P.pressure_keep,
                                         P.pressure_keep_distance * l0);
    std::vector<Vec<D>> grad_kept;  // grad(theta p^n) of the per-row field, mirrors with their source's theta
    if (!keep_.empty()) {
      std::vector<double> kept(all.size());
      for (std::size_t j = 0; j < all.size(); ++j)
        kept[j] = keep_[j < un ? j : static_cast<std::size_t>(mirrors[j - un].source)] * pall[j];
      grad_kept.assign(all.size(), Vec<D>::Zero());
      pressure_gradient(kept, grad_kept);
      info.kept_rows = std::count_if(keep_.begin(), keep_.end(), [](double k) { return k < 1.0; });
    }
    for (std::size_t i = 0; i < un; ++i) {
      if (!prescribed_.empty() && prescribed_[i]) continue;
      if (keep_.empty())
        ustar[i] -= (P.pressure_keep * dt / P.rho) * gradp_old[i];
      else
        ustar[i] -= (dt / P.rho) * grad_kept[i];
    }
  } else {
    keep_.clear();
  }
  // theta of row i (the scalar unless a per-row field is asked for).
  const auto theta = [&](std::size_t i) { return keep_.empty() ? P.pressure_keep : keep_[i]; };
  if (P.nu > 0.0) {
    // Per component: u_m = f u_s + b. No-slip: f = -1, b = 2 u_w. Slip: the diagonal of the
    // reflection (exact for walls along the axes; the off-diagonal coupling is dropped).
    for (int k = 0; k < D; ++k) {
      std::vector<AffineImage> images(mirrors.size());
      std::vector<double> b(mirrors.size());
      for (std::size_t m = 0; m < mirrors.size(); ++m) {
        const double f = P.wall_bc == pp::VelocityBc::no_slip ? -1.0 : mirrors[m].reflection(k, k);
        images[m] = {mirrors[m].source, f};
        b[m] = (1.0 - f) * uw[m][k];
      }
      // No-slip images fold with f = -1 in every component: the D matrices are the same and one
      // setup serves them all (the wall velocity enters the right-hand side only). Slip images
      // fold with the reflection's diagonal, which differs per component.
      const bool setup_needed = k == 0 || P.wall_bc != pp::VelocityBc::no_slip;
      std::vector<double> rhs(un), sol(un);
      for (std::size_t i = 0; i < un; ++i) rhs[i] = sol[i] = ustar[i][k];
      add_image_constants(nbr, lap, n, b, dt * P.nu, rhs, prescribed_);
      if (setup_needed || observer_) {
        CsrMatrix a = assemble_implicit(nbr, lap, n, images, dt * P.nu, 1.0, prescribed_);
        if (observer_) observer_(std::string("viscous_") + "xyz"[k], a, rhs);
        if (setup_needed) viscous_solver_->setup(std::move(a));  // not needed after: no copy
      }
      const auto rep = viscous_solver_->solve(rhs, sol);
      if (!rep.converged)
        throw Error("flow: viscous solve (component " + std::to_string(k) + ") did not converge at step " +
                    std::to_string(steps_) + ": relative residual " + std::to_string(rep.relative_residual));
      info.viscous_iterations += rep.iterations;
      for (std::size_t i = 0; i < un; ++i) ustar[i][k] = sol[i];
    }
  }
  info.viscous_seconds = since(t_visc);

  // 4. Pressure Poisson: -L p = -(rho/dt) div u*, Neumann + hydrostatic mirrors, Dirichlet surface.
  const auto t_ppe = Clock::now();
  std::vector<Vec<D>> um(mirrors.size());
  pp::mirror_velocities<D>(walls, mirrors, ustar, P.wall_bc, um);
  std::vector<std::uint8_t> near_surface(un, 0);
  for (index_t i = 0; i < n; ++i)
    for (auto j : nbr.of(i))
      if (j < n && surface_[static_cast<std::size_t>(j)]) near_surface[static_cast<std::size_t>(i)] = 1;
  auto density = density_source(number_density, near_surface, n0_, P.density_relaxation, P.rho, dt);
  if (info.surface == 0 && P.closed_volume) {
    // No free surface: the liquid's volume is fixed by the walls, and an all-Neumann PPE takes
    // only a source of zero mean (anything else piles up at the particle that fixes the
    // constant). The density term then only redistributes: its mean is removed. (Through an
    // outflow the volume may change: closed_volume = false keeps the mean.)
    double mean = 0.0;
    long long count = 0;
    for (std::size_t i = 0; i < un; ++i)
      if (outlet_.empty() || !outlet_[i]) mean += density[i], ++count;
    if (count > 0) mean /= static_cast<double>(count);
    for (auto& d : density) d -= mean;
  }
  std::vector<double> rhs(un, 0.0), sol(p_);
  if (P.incremental) std::fill(sol.begin(), sol.end(), 0.0);  // phi's guess
  // consistent_source: the pinned particle's own PDE right-hand side (its row is the pin's).
  const bool consistent = P.consistent_source && info.surface == 0;
  const index_t anchor = consistent ? consistent_anchor(fixed) : -1;
  double anchor_rhs = 0.0;
  for (index_t i = 0; i < n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (i != anchor && (surface_[si] || (!outlet_.empty() && outlet_[si]))) {
      fixed[si] = 1;
      double depth_force = 0.0;
      if (surface_[si] && outward[si].norm() > 0.0) depth_force = std::max(0.0, -P.gravity.dot(outward[si].normalized()));
      rhs[si] = sol[si] = P.rho * depth_force * 0.5 * l0;
      if (!surface_[si] && !outlet_p_.empty()) rhs[si] = sol[si] = outlet_p_[si];
      if (P.incremental) rhs[si] = sol[si] = rhs[si] - theta(si) * p_[si];  // the increment to the fixed value
      continue;
    }
    double div = 0.0;
    for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
      const auto j = static_cast<std::size_t>(nbr.col[static_cast<std::size_t>(q)]);
      const Vec<D>& uj = j < un ? ustar[j] : um[j - un];
      div += c.gradient[static_cast<std::size_t>(q)].dot(uj - ustar[si]);
    }
    // A prescribed particle's velocity is not corrected, so its row has no source: its pressure
    // only continues the field for the neighbours' gradients (an inflow buffer: Laplace p = 0).
    const bool given = !prescribed_.empty() && prescribed_[si];
    if (!pn_all.empty()) {
      // s = epsilon l0^2/mu (L p^n)_i, zero in wall rows when asked for (stabilisation_interior).
      // Difference form: minus (D G p^n)_i, a mirror's G p^n its source's.
      double lp = 0.0;
      bool wall_row = false;
      for (offset_t q = nbr.row_ptr[i]; q < nbr.row_ptr[i + 1]; ++q) {
        const auto j = static_cast<std::size_t>(nbr.col[static_cast<std::size_t>(q)]);
        lp += lap[static_cast<std::size_t>(q)] * (pn_all[j] - pn_all[si]);
        if (P.stabilisation_difference) {
          const auto sj = j < un ? j : static_cast<std::size_t>(mirrors[j - un].source);
          lp -= c.gradient[static_cast<std::size_t>(q)].dot(gradp_old[sj] - gradp_old[si]);
        }
        wall_row = wall_row || j >= un;
      }
      if (!(P.stabilisation_interior && wall_row)) div -= P.pressure_stabilisation * l0 * l0 / (P.rho * P.nu) * lp;
    }
    if (i == anchor) {
      anchor_rhs = given ? 0.0 : -(P.rho / dt) * div + density[si];
      fixed[si] = 1;
      rhs[si] = sol[si] = P.incremental ? -theta(si) * p_[si] : 0.0;  // as an outlet's (p = 0)
      continue;
    }
    rhs[si] = given ? 0.0 : -(P.rho / dt) * div + density[si];
    if (!surface_[si] && !near_surface[si])
      info.density_error = std::max(info.density_error, std::abs(number_density[si] - n0_) / n0_);
  }
  if (std::find(fixed.begin(), fixed.end(), std::uint8_t{1}) == fixed.end()) {
    // A closed domain: the pressure is defined up to a constant, fixed by particle 0.
    fixed[0] = 1;
    rhs[0] = sol[0] = 0.0;
  }
  std::vector<AffineImage> images(mirrors.size());
  std::vector<double> b(mirrors.size());
  for (std::size_t m = 0; m < mirrors.size(); ++m) {
    images[m] = {mirrors[m].source, 1.0};
    // The increment's mirrors are plain Neumann: the hydrostatic part is in p^n. Consistent: they
    // carry the share 1 - theta of p^n's mirror constants that the fixed point's phi is of p.
    b[m] = P.incremental ? 0.0 : P.rho * P.gravity.dot(mirrors[m].position - x_[static_cast<std::size_t>(mirrors[m].source)]);
    if (P.incremental && P.consistent_increment)
      b[m] = (1.0 - theta(static_cast<std::size_t>(mirrors[m].source))) * mirror_constant[m];
  }
  if (!P.incremental && P.wall_pressure == WallPressure::viscous && P.nu > 0.0 &&
      P.wall_bc == pp::VelocityBc::no_slip) {
    // p_m = p_s + (x_m - x_s).(rho g + mu lap u*): the source's viscous term, carried over the
    // wall to first order (a face mirror: dp/dn = rho g.n + mu lap u.n at the wall). No-slip
    // only: the vorticity's mirror rule (flow/wall_pressure.hpp) is that of a no-slip wall.
    const auto gv = viscous_wall_gradient<D>(nbr, c, mirrors, ustar, um, P.rho * P.nu);
    for (std::size_t m = 0; m < mirrors.size(); ++m) {
      const auto s = static_cast<std::size_t>(mirrors[m].source);
      b[m] += gv[s].dot(mirrors[m].position - x_[s]);
    }
  }
  CsrMatrix a = assemble_implicit(nbr, lap, n, images, 1.0, 0.0, fixed);
  add_image_constants(nbr, lap, n, b, 1.0, rhs, fixed);
  if (observer_) observer_("pressure", a, rhs);
  ppe_solver_->setup(std::move(a));  // not needed after: no copy
  const auto rep = ppe_solver_->solve(rhs, sol);
  if (!rep.converged)
    throw Error("flow: pressure solve did not converge at step " + std::to_string(steps_) +
                ": relative residual " + std::to_string(rep.relative_residual));
  info.ppe_iterations = rep.iterations;
  if (consistent)  // the second solve and the shift (flow/consistent_source.hpp)
    info.source_shift = make_source_consistent(*ppe_solver_, nbr, lap, n, images, b, fixed, anchor, anchor_rhs, sol,
                                               info.ppe_iterations, steps_);
  const std::vector<double> phi = sol;
  if (P.incremental)
    for (std::size_t i = 0; i < un; ++i) p_[i] = theta(i) * p_[i] + phi[i];
  else
    p_ = sol;
  info.ppe_seconds = since(t_ppe);

  // 5. Pressure gradient (mirror pressures), gravity, move.
  // Incremental: the correction is grad phi (Neumann mirrors, no gravity: that is in p^n).
  std::vector<double> pall(all.size());
  std::copy(phi.begin(), phi.end(), pall.begin());
  // The PPE's mirror values (b: hydrostatic, plus the viscous term when asked for; zero for the
  // incremental correction, whose hydrostatic part is in p^n, unless consistent_increment).
  for (std::size_t m = 0; m < mirrors.size(); ++m) pall[un + m] = phi[static_cast<std::size_t>(mirrors[m].source)] + b[m];
  std::vector<Vec<D>> grad(all.size(), Vec<D>::Zero());
  pressure_gradient(pall, grad);
  double umax = 0.0;
  for (std::size_t i = 0; i < un; ++i) {
    if (prescribed_.empty() || !prescribed_[i]) u_[i] = ustar[i] - (dt / P.rho) * grad[i] + dt * P.gravity;
    umax = std::max(umax, u_[i].norm());
  }
  ustar_ = ustar;
  xstar_ = x_;
  for (std::size_t i = 0; i < un; ++i) x_[i] += dt * u_[i];
  if (P.shifting > 0.0 && umax > 0.0) {
    // Xu et al. 2009: dr_i = beta rbar_i^2 U_max dt sum_j r_ij / |r_ij|^3 (fluid and mirrors).
    std::vector<Vec<D>> shift(un, Vec<D>::Zero());
    for (index_t i = 0; i < n; ++i) {
      const auto si = static_cast<std::size_t>(i);
      if (surface_[si] || (!prescribed_.empty() && prescribed_[si])) continue;
      Vec<D> s = Vec<D>::Zero();
      double rbar = 0.0;
      int cnt = 0;
      for (auto j : nbr.of(i)) {
        const Vec<D> r = all[si] - all[static_cast<std::size_t>(j)];
        const double d = r.norm();
        if (d > 0.0) s += r / (d * d * d), rbar += d, ++cnt;
      }
      if (cnt) rbar /= cnt;
      shift[si] = P.shifting * rbar * rbar * umax * dt * s;
      // Capped (shifting_limit): an impeller started in still liquid overshoots the tip speed
      // (u_max dt = 1.4 l0 in the tank's first step) and the sum over a neighbourhood cut by a
      // thin plate is large: uncapped, thousands of particles moved more than l0/5 in that step,
      // some of them into the solids (docs/tank.md, the push-outs).
      const double limit = P.shifting_limit * l0, len = shift[si].norm();
      if (limit > 0.0 && len > limit) shift[si] *= limit / len;
    }
    for (std::size_t i = 0; i < un; ++i) x_[i] += shift[i];
  }
  if (P.wall_guard) info.put_back = pp::keep_in_front<D>(mirrors_.index(), xstar_, x_, u_, 0.25 * l0);
  t_ += dt;
  ++steps_;
  info.seconds = since(t_step);
  return info;
}

template class FlowSolver<2>;
template class FlowSolver<3>;

}  // namespace pamg::mps::flow
