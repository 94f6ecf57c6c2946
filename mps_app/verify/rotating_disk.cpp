#include "verify/rotating_disk.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <span>

#include "pamg/particles/neighbors.hpp"

#include "flow/anderson.hpp"
#include "flow/frozen.hpp"
#include "flow/interior_stress.hpp"
#include "flow/projection.hpp"
#include "flow/wall_stress.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::verify {

namespace pp = pamg::particles;
using V3 = pp::Vec<3>;

double disk_spheroidal_lambda(double r, double z, double a) {
  // r^2 / (a^2 (1 + s)) + z^2 / (a^2 s) = 1 with s = l^2: s^2 + s (1 - rho^2 - zeta^2) - zeta^2 = 0.
  const double rho2 = (r * r) / (a * a), zeta2 = (z * z) / (a * a), b = rho2 + zeta2 - 1.0;
  const double s = 0.5 * (b + std::sqrt(b * b + 4.0 * zeta2));
  return std::sqrt(std::max(0.0, s));
}

double disk_rotation_factor(double r, double z, double a) {
  const double l = disk_spheroidal_lambda(r, z, a);
  return (2.0 / std::numbers::pi) * (std::atan2(1.0, l) - l / (1.0 + l * l));
}

double sphere_rotation_factor(double r, double z, double a) {
  const double R = std::sqrt(r * r + z * z);
  return R <= a ? 1.0 : std::pow(a / R, 3);
}

namespace {

constexpr double kA = 1.0, kOmega = 1.0, kRho = 1.0;

// A polyhedral sphere of `sides` meridians and sides/2 bands (planar trapezoids, triangles at
// the poles), vertices on the sphere, normals out (into the liquid).
void add_sphere(pp::Walls<3>& walls, double a, int sides, int body) {
  const int bands = std::max(2, sides / 2);
  auto point = [&](int band, int k) -> V3 {
    if (band == 0) return V3(0.0, 0.0, a);
    if (band == bands) return V3(0.0, 0.0, -a);
    const double th = std::numbers::pi * band / bands, ph = 2.0 * std::numbers::pi * (k % sides) / sides;
    return V3(a * std::sin(th) * std::cos(ph), a * std::sin(th) * std::sin(ph), a * std::cos(th));
  };
  for (int b = 0; b < bands; ++b)
    for (int k = 0; k < sides; ++k) {
      // Counter-clockwise seen from outside: along +phi on the lower circle, then up.
      std::vector<V3> q;
      if (b + 1 < bands) q.push_back(point(b + 1, k)), q.push_back(point(b + 1, k + 1));
      else q.push_back(point(bands, 0));
      if (b > 0) q.push_back(point(b, k + 1)), q.push_back(point(b, k));
      else q.push_back(point(0, 0));
      walls.add_polygon(q, body, "sphere");
    }
}

struct Body {
  const RotatingDiskParams& p;
  double l0, mu;
  // The disk's own frame: (radial, axial) = (|(x, y)|, z) or, broadside, (|(y, z)|, x).
  double radial(const V3& x) const { return p.broadside ? std::hypot(x[1], x[2]) : x.head<2>().norm(); }
  double axial(const V3& x) const { return p.broadside ? x[0] : x[2]; }
  double factor(const V3& x) const {
    const double r = x.head<2>().norm();
    return p.sphere ? sphere_rotation_factor(r, x[2], kA) : disk_rotation_factor(r, x[2], kA);
  }
  V3 exact(const V3& x) const {
    if (p.broadside) return broadside_disk_field(x, kA, kOmega, mu).u;
    return kOmega * factor(x) * V3(-x[1], x[0], 0.0);
  }
  double exact_pressure(const V3& x) const { return p.broadside ? broadside_disk_field(x, kA, kOmega, mu).p : 0.0; }
  // Distance band coordinate: l (disk) or R/a - 1 (sphere).
  double band(const V3& x) const {
    return p.sphere ? x.norm() / kA - 1.0 : disk_spheroidal_lambda(radial(x), axial(x), kA);
  }
  // Lower bound of the distance to the solid (0 inside), the rim's apothem for the prism.
  double distance(const V3& x) const {
    if (p.sphere) return std::max(0.0, x.norm() - kA);
    const double apothem = kA * std::cos(std::numbers::pi / p.sides);
    const double dz = std::max(0.0, std::abs(axial(x)) - 0.5 * p.thickness * l0);
    const double dr = std::max(0.0, radial(x) - apothem);
    return std::hypot(dz, dr);
  }
};

// The disk of add_cylinder (axis z) turned edge-up: (x, y, z) -> (z, x, y), a proper rotation
// that takes the axis to e_x and keeps the polygons' orientation.
void add_broadside_disk(pp::Walls<3>& walls, double a, int sides, double half, int body) {
  pp::Walls<3> flat;
  pp::add_cylinder<3>(flat, V3::Zero(), a, sides, false, 0, -half, half, true);
  for (index_t q = 0; q < flat.size(); ++q) {
    std::vector<V3> v;
    for (std::size_t k = 0; k < flat.polygon(q).size(); ++k) {
      const V3 y = flat.vertex(q, static_cast<int>(k));
      v.push_back(V3(y[2], y[0], y[1]));
    }
    walls.add_polygon(v, body, "broadside disk");
  }
}

// The torque about z that the liquid inside a sphere of radius R gets through it from the
// liquid outside, -integral (x x sigma r_hat)_z dS, as a shell average over |x| in R +/- w:
// each particle's volume l0^3 (a lattice), its sigma from a quadratic least-squares fit of u and
// p over the fluid within `fit` (weights (1 - r/fit)^2). In a steady Stokes flow it is the
// body's drive torque whatever R: a second route that takes no wall value.
double shell_torque(std::span<const V3> x, std::span<const V3> u, std::span<const double> p, double mu, double R,
                    double w, double l0, double fit) {
  std::vector<V3> targets;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::abs(x[i].norm() - R) < w) targets.push_back(x[i]);
  const auto sigma = flow::interior_stress(x, u, p, mu, targets, fit);
  double sum = 0.0;
  for (std::size_t k = 0; k < targets.size(); ++k)
    sum += targets[k].cross(sigma[k] * targets[k].normalized())[2] * l0 * l0 * l0;
  return -sum / (2.0 * w);
}

}  // namespace

RotatingDiskResult run_rotating_disk(const RotatingDiskParams& p) {
  if (!(p.resolution >= 1.0)) throw Error("verify rotating-disk: resolution (a / l0) must be >= 1");
  if (!(p.outer > 1.2)) throw Error("verify rotating-disk: outer (R_out / a) must be > 1.2");
  if (!(p.reynolds > 0.0 && p.reynolds <= 1.0)) throw Error("verify rotating-disk: Re must be in (0, 1]");
  if (!p.sphere && !(p.thickness > 0.0)) throw Error("verify rotating-disk: thickness must be positive");
  if (p.sides < 6) throw Error("verify rotating-disk: at least 6 sides");
  if (p.steps < 1 || !(p.dt > 0.0)) throw Error("verify rotating-disk: steps >= 1 and dt > 0 required");
  if (p.broadside && p.sphere) throw Error("verify rotating-disk: --broadside is a disk case, not with --sphere");
  if (p.broadside && p.moving)
    throw Error("verify rotating-disk: --broadside needs the fixed layout (the exact field turns with the disk)");
  if (!(p.pressure_keep >= 0.0 && p.pressure_keep <= 1.0))
    throw Error("verify rotating-disk: --pressure-keep must be in [0, 1], got " + std::to_string(p.pressure_keep));
  if ((p.pressure_keep < 1.0 || p.consistent_increment || p.stabilisation > 0.0 || p.stabilisation_interior) &&
      !p.incremental)
    throw Error("verify rotating-disk: --pressure-keep, --consistent-increment and --stabilisation need --incremental");
  if (!(p.stabilisation >= 0.0 && p.stabilisation < 1e3))
    throw Error("verify rotating-disk: --stabilisation must be in [0, 1000) (l0^2 / mu), got " + std::to_string(p.stabilisation));
  if (!(p.dt_l0 >= 0.0)) throw Error("verify rotating-disk: --dt-l0 must be positive (0: --dt)");
  if (p.anderson_depth < 0 || p.anderson_depth > 200)
    throw Error("verify rotating-disk: --anderson (depth) must be in 1 to 200, got " + std::to_string(p.anderson_depth));
  if (!(p.residual_tolerance >= 0.0 && p.residual_tolerance < 1.0))
    throw Error("verify rotating-disk: --residual-tolerance must be in (0, 1), got " + std::to_string(p.residual_tolerance));
  if ((p.anderson_depth > 0 || p.start_steps > 0) && (p.moving || !p.incremental))
    throw Error("verify rotating-disk: --anderson and --start-steps need --incremental on the fixed layout");
  if (p.start_steps < 0 || p.start_steps >= p.steps ||
      (p.start_steps > 0) != (p.start_pressure_keep >= 0.0 || p.start_stabilisation >= 0.0))
    throw Error("verify rotating-disk: --start-steps (below --steps) and --start-pressure-keep or "
                "--start-stabilisation go together");
  if (p.start_pressure_keep > 1.0 || p.start_stabilisation >= 1e3)
    throw Error("verify rotating-disk: --start-pressure-keep must be in [0, 1] and --start-stabilisation in [0, 1000)");
  const auto t0 = std::chrono::steady_clock::now();
  const double l0 = kA / p.resolution, re = p.radius * l0, nu = kOmega * kA * kA / p.reynolds;
  const double r_out = p.outer * kA, r_shell = r_out + re + 0.5 * l0;
  const Body body{p, l0, kRho * nu};

  pp::Walls<3> walls;
  pp::RigidMotion<3> motion;
  motion.omega = kOmega;
  const int b = walls.add_body(motion);
  if (p.sphere) add_sphere(walls, kA, p.sides, b);
  else if (p.broadside) add_broadside_disk(walls, kA, p.sides, 0.5 * p.thickness * l0, b);
  else pp::add_cylinder<3>(walls, V3::Zero(), kA, p.sides, false, b, -0.5 * p.thickness * l0, 0.5 * p.thickness * l0, true);
  std::vector<index_t> polygons, rim;
  for (index_t q = 0; q < walls.size(); ++q) {
    polygons.push_back(q);
    if (!p.sphere && std::abs(walls.normal(q)[p.broadside ? 0 : 2]) < 0.5) rim.push_back(q);
  }

  // Cell centres of a lattice centred on the axis and on the disk's mid-plane.
  std::vector<V3> x, u;
  std::vector<double> p0;
  std::vector<std::uint8_t> prescribed;
  const int n = static_cast<int>(std::ceil(r_shell / l0));
  for (int i = -n; i < n; ++i)
    for (int j = -n; j < n; ++j)
      for (int k = -n; k < n; ++k) {
        const V3 y((i + 0.5) * l0, (j + 0.5) * l0, (k + 0.5) * l0);
        if (y.norm() > r_shell || body.distance(y) < p.clearance * l0) continue;
        x.push_back(y);
        const bool given = y.norm() > r_out;
        prescribed.push_back(given);
        u.push_back(given || !p.from_rest ? body.exact(y) : V3::Zero());
        p0.push_back(given || !p.from_rest ? body.exact_pressure(y) : 0.0);
      }
  RotatingDiskResult r;
  r.particles = static_cast<long long>(x.size());
  r.prescribed = std::count(prescribed.begin(), prescribed.end(), std::uint8_t{1});
  r.l0 = l0;
  r.dt = p.dt_l0 > 0.0 ? p.dt_l0 * l0 * l0 / nu : p.dt * kA * kA / nu;
  r.mu = kRho * nu;
  r.torque_exact = (p.sphere ? 8.0 * std::numbers::pi : 32.0 / 3.0) * r.mu * kOmega * std::pow(kA, 3);
  r.torque_exact_pressure = p.broadside ? r.torque_exact : 0.0;

  flow::FlowParams<3> fp;
  fp.spacing = l0;
  fp.radius = p.radius;
  fp.rho = kRho;
  fp.nu = nu;
  fp.dt = r.dt;
  fp.free_surface = false;
  fp.closed_volume = false;  // the shell carries p = 0
  fp.shifting = p.shifting;
  fp.shifting_limit = p.shifting_limit;
  fp.backend = p.backend;
  fp.incremental = p.incremental;
  fp.pressure_keep = p.pressure_keep;
  fp.consistent_increment = p.consistent_increment;
  fp.pressure_stabilisation = p.stabilisation;
  fp.stabilisation_interior = p.stabilisation_interior;
  fp.stabilisation_difference = p.stabilisation_difference;
  if (p.hydrostatic_wall) fp.wall_pressure = flow::WallPressure::hydrostatic;
  const std::vector<V3> lattice = x;
  flow::FlowSolver<3> solver(walls, fp, x, u);
  solver.reset_particles(x, u, p0);
  solver.set_prescribed(prescribed);
  solver.set_pressure_outlet(prescribed);
  // The outer shell at the exact pressure (broadside; 0 elsewhere, where it is constant).
  std::vector<double> outlet_p(x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (prescribed[i]) outlet_p[i] = p0[i];
  solver.set_pressure_outlet_values(outlet_p);

  flow::WallStressOptions<3> wo;
  wo.radius = p.fit_radius * l0;
  wo.spacing = l0;
  wo.density = kRho;
  wo.viscosity = nu;
  // The fixed-point solve's norm (as the tank's): a velocity by Omega a, a pressure by mu Omega a / l0.
  std::vector<double> weight(4 * x.size(), 1.0 / (kOmega * kA));
  for (std::size_t i = 0; i < x.size(); ++i) weight[4 * i + 3] = l0 / (r.mu * kOmega * kA);
  flow::AndersonParams ap;
  ap.depth = std::max(1, p.anderson_depth);
  auto anderson = std::make_unique<flow::Anderson>(weight.size(), ap, weight);
  const bool continuation = p.start_steps > 0;
  if (continuation)
    solver.set_stabilisation(p.start_pressure_keep >= 0.0 ? p.start_pressure_keep : p.pressure_keep,
                             p.start_stabilisation >= 0.0 ? p.start_stabilisation : p.stabilisation);
  double residual0 = 0.0;
  for (int s = 0; s < p.steps; ++s) {
    if (continuation && s == p.start_steps) {  // the run's own stabilisation from the state reached
      solver.set_stabilisation(p.pressure_keep, p.stabilisation);
      anderson = std::make_unique<flow::Anderson>(weight.size(), ap, weight);  // another map: no history
    }
    // Frozen: the step of the tank's frozen-rotor evaluation (flow/frozen.hpp), particles put
    // back on the lattice; moving: particles moved, the polygons turned after the measurements.
    const std::vector<V3> before = solver.velocities();
    const std::vector<double> state_before = p.moving ? std::vector<double>{} : flow::frozen_state<3>(solver);
    const auto info = p.moving ? solver.step() : flow::frozen_step<3>(solver, lattice, prescribed).step;
    r.mirrors = info.mirrors;
    ++r.steps;
    // The torque on the walls the step solved with (before they turn), at the solved positions.
    const auto& xs = solver.predicted_positions();
    const auto& us = p.stress_from_predicted ? solver.predicted() : solver.velocities();
    const auto f = flow::wall_stress<3>(walls, polygons, xs, us, solver.pressures(), wo);
    r.torque_flow = -f.torque;
    r.torque_flow_pressure = -f.pressure_torque;
    if (!rim.empty()) r.torque_rim = -flow::wall_stress<3>(walls, rim, xs, us, solver.pressures(), wo).torque;
    std::vector<V3> ue(xs.size());
    std::vector<double> pe(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) ue[i] = body.exact(xs[i]), pe[i] = body.exact_pressure(xs[i]);
    const auto fe = flow::wall_stress<3>(walls, polygons, xs, ue, pe, wo);
    r.torque_fit_exact = -fe.torque;
    r.torque_fit_exact_pressure = -fe.pressure_torque;
    for (int k = 0; k < 2; ++k) {
      r.torque_shells[k] = shell_torque(xs, us, solver.pressures(), r.mu, (1.5 + 0.5 * k) * kA, l0, l0, 2.5 * l0);
      r.torque_shells_exact[k] = shell_torque(xs, ue, pe, r.mu, (1.5 + 0.5 * k) * kA, l0, l0, 2.5 * l0);
    }
    const double previous_change = r.max_change;
    r.max_change = 0.0;
    for (std::size_t i = 0; i < before.size(); ++i)
      if (!prescribed[i]) r.max_change = std::max(r.max_change, (solver.velocities()[i] - before[i]).norm() / (kOmega * kA));
    r.growth = previous_change > 0.0 ? r.max_change / previous_change : 0.0;
    // The field over the interior at the solved positions.
    const double edges[5] = {0.0, p.sphere ? 0.25 : 0.4, p.sphere ? 0.5 : 0.8, p.sphere ? 1.0 : 1.2, 1e30};
    r.max_ratio = r.field_error = 0.0;
    for (auto& bd : r.bands) bd = {};
    long long interior = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (prescribed[i]) continue;
      const double rr = xs[i].head<2>().norm();
      const double uphi = (xs[i][0] * us[i][1] - xs[i][1] * us[i][0]) / rr;
      // Broadside: the band's gain sum u.u_e / sum |u_e|^2 (`measured`, against 1) and the
      // largest |u| / (Omega a) instead of u_phi / (Omega r).
      const double ratio = uphi / (kOmega * rr), fe = body.factor(xs[i]);
      r.max_ratio = std::max(r.max_ratio, p.broadside ? us[i].norm() / (kOmega * kA) : ratio);
      r.field_error += (us[i] - ue[i]).squaredNorm();
      ++interior;
      const double c = body.band(xs[i]);
      for (int k = 0; k < 4; ++k)
        if (c >= edges[k] && c < edges[k + 1]) {
          auto& bd = r.bands[k];
          ++bd.count;
          bd.measured += p.broadside ? us[i].dot(ue[i]) : ratio;
          bd.exact += p.broadside ? ue[i].squaredNorm() : fe;
          bd.rms += p.broadside ? (us[i] - ue[i]).squaredNorm() / (kOmega * kOmega * kA * kA)
                                : std::pow((ratio - fe) * rr / kA, 2);
        }
    }
    r.field_error = std::sqrt(r.field_error / std::max(1LL, interior)) / (kOmega * kA);
    for (int k = 0; k < 4; ++k) {
      auto& bd = r.bands[k];
      bd.from = edges[k];
      bd.to = k == 3 ? (p.sphere ? p.outer - 1.0 : disk_spheroidal_lambda(r_out, 0.0, kA)) : edges[k + 1];
      if (bd.count && p.broadside) bd.measured /= bd.exact, bd.exact = 1.0, bd.rms = std::sqrt(bd.rms / bd.count);
      else if (bd.count) bd.measured /= bd.count, bd.exact /= bd.count, bd.rms = std::sqrt(bd.rms / bd.count);
    }
    RotatingDiskStep h;
    h.step = r.steps;
    h.pressure_keep = solver.params().pressure_keep;
    h.stabilisation = solver.params().pressure_stabilisation;
    h.shell[0] = r.torque_shells[0] / r.torque_exact;
    h.shell[1] = r.torque_shells[1] / r.torque_exact;
    h.wall = r.torque_flow / r.torque_exact;
    h.max_change = r.max_change;
    h.growth = r.growth;
    if (!p.moving) {
      const std::vector<double> state = flow::frozen_state<3>(solver);
      double res = 0.0;
      for (std::size_t i = 0; i < state.size(); ++i) res += std::pow(weight[i] * (state[i] - state_before[i]), 2);
      res = std::sqrt(res);
      if (s == 0) residual0 = res > 0.0 ? res : 1.0;
      h.residual = r.residual = res / residual0;
      r.converged = p.residual_tolerance > 0.0 && r.residual < p.residual_tolerance;
      if (p.anderson_depth > 0 && !r.converged && s + 1 < p.steps) {
        // The next state from (s, step(s)); the last step's output stays the result.
        flow::set_frozen_state<3>(solver, lattice, anderson->next(state_before, state));
        r.anderson_restarts = anderson->restarts();
        r.anderson_dropped = anderson->dropped();
      }
    }
    r.history.push_back(h);
    if (r.converged) break;
    if (p.moving) {
      std::vector<V3> xn = solver.positions(), un = solver.velocities();
      walls.advance(r.dt);
      solver.walls_moved();
      for (std::size_t i = 0; i < xn.size(); ++i)
        if (prescribed[i]) un[i] = body.exact(xn[i]);
      solver.reset_particles(xn, un, solver.pressures());
    }
  }
  r.inside = 0;
  for (const auto& y : solver.positions())
    if (body.distance(y) <= 0.0) ++r.inside;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace pamg::mps::verify
