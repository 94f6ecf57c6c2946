#include "dam_break/simulation.hpp"
#include "dam_break/step_helpers.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/run_script.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/assembly.hpp"
#include "pamg/particles/mps_dynamics.hpp"
#include "pamg/particles/output.hpp"

namespace pamg::mps::dam_break {

namespace pp = pamg::particles;
using pp::Kind;
using pp::Role;

using detail::Clock;
using detail::since;
using detail::stop;

Simulation::Simulation(const Scene& scene)
    : scene_(scene), l0_(scene.spacing()), search_(scene.re_laplacian * scene.spacing()) {
  scene_.validate();
  p_density_ = pp::mps_lattice<2>(scene_.re_density, l0_);
  p_gradient_ = pp::mps_lattice<2>(scene_.re_gradient, l0_);
  p_laplacian_ = pp::mps_lattice<2>(scene_.re_laplacian, l0_);
  backend_ = make_backend(scene_.solver, backend_params());

  // Koshizuka & Oka (1996) geometry: the column at the left wall, the tank open at the top.
  const double a = scene_.column_width, h = scene_.column_height, w = scene_.tank_width;
  const int nx = static_cast<int>(std::lround(a / l0_));
  const int ny = static_cast<int>(std::lround(h / l0_));
  const int mx = static_cast<int>(std::lround(w / l0_));
  const int my = static_cast<int>(std::lround(scene_.wall_height / l0_));
  const double rho = scene_.density, g = scene_.gravity;
  const double top = ny * l0_;  // the free surface of the column
  const bool mirror = scene_.walls == WallModel::mirror;
  set_.reserve(static_cast<std::size_t>(nx) * ny + (mirror ? 0 : 4 * (mx + my)));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double y = (j + 0.5) * l0_;
      // Hydrostatic pressure as the first guess: the PPE starts close to its answer.
      set_.add(Vec2((i + 0.5) * l0_, y), Kind::fluid, Vec2::Zero(), rho * g * (top - y));
    }
  if (mirror) build_walls();
  const int layers = mirror ? 0 : scene_.wall_layers + scene_.dummy_layers;
  for (int j = -layers; j < my; ++j)
    for (int i = -layers; i < mx + layers; ++i) {
      if (i >= 0 && i < mx && j >= 0) continue;  // inside the tank
      // depth into the wall: distance in layers from the tank interior
      const int di = i < 0 ? -i - 1 : (i >= mx ? i - mx : -1);
      const int dj = j < 0 ? -j - 1 : -1;
      const int depth = std::max(di, dj);
      const double y = (j + 0.5) * l0_;
      const Kind k = depth < scene_.wall_layers ? Kind::wall : Kind::dummy;
      set_.add(Vec2((i + 0.5) * l0_, y), k, Vec2::Zero(),
               k == Kind::wall ? rho * g * std::max(top - y, 0.0) : 0.0);
    }
  id_.resize(set_.position.size());
  for (std::size_t i = 0; i < id_.size(); ++i) id_[i] = static_cast<long long>(i);
  if (scene_.reorder_every > 0) {
    const auto perm = pp::spatial_order<2>(set_.position);
    pp::reorder(set_, perm);
    id_ = pp::permuted(id_, perm);
  }
  n_.assign(set_.position.size(), p_density_.n0);
  fluid_neighbors_.assign(set_.position.size(), 0);
}

Simulation::~Simulation() = default;

long long Simulation::particle_count(const Scene& sc) {
  // The same lattice as the constructor.
  const double l0 = sc.spacing();
  const long long nx = std::lround(sc.column_width / l0), ny = std::lround(sc.column_height / l0);
  const long long mx = std::lround(sc.tank_width / l0), my = std::lround(sc.wall_height / l0);
  if (sc.walls == WallModel::mirror) return nx * ny;
  const long long layers = sc.wall_layers + sc.dummy_layers;
  return nx * ny + (mx + 2 * layers) * (my + layers) - mx * my;
}

long long Simulation::count(Kind k) const {
  return std::count(set_.kind.begin(), set_.kind.end(), k);
}

void Simulation::restore(const Snapshot& s) {
  set_ = s.set;
  id_ = s.id;
  t_ = s.t;
  steps_ = s.steps;
  nbr_valid_ = false;
  // A snapshot of another particle count (verify corner gives a built Simulation its own
  // scene): the per-particle arrays the next step writes must match it.
  if (n_.size() != set_.position.size()) {
    n_.assign(set_.position.size(), p_density_.n0);
    fluid_neighbors_.assign(set_.position.size(), 0);
  }
}

Params Simulation::backend_params() const {
  // The library's default method (auto: FCG, quality pairing, line smoother decided per level),
  // measured as the app's choice with reuse in session 12 (docs/dam-break.md, "Reuse between
  // steps"): PPE CPU per step within noise of FCG with plain or quality pairing and 0.87-0.93x
  // PA-AMG/BiCGSTAB's at 5 000 and 2e4 fluid particles, 1 thread.
  Params p;
  p.krylov.tolerance = scene_.tolerance;
  p.krylov.max_iterations = scene_.max_iterations;
  p.reuse.enabled = scene_.reuse;
  // The coarsest factorisation is most of the setup of small runs; kept while its rows stay
  // (measured: the same iterations over 20 steps at 5000 and 20000 particles, docs/dam-break.md).
  p.reuse.keep_coarse_factor = true;
  // The PPE is symmetric by construction (c_ij = c_ji; an image's coupling goes to its source's
  // column, met from both sides): no symmetry test at each setup or remap, a random-access pass
  // over the matrix that was a quarter of a remap (docs/dam-break.md).
  p.hierarchy.symmetry = Symmetry::symmetric;
  return p;
}

void Simulation::set_solver(const std::string& name) { set_solver(name, scene_.reuse); }

void Simulation::set_solver(const std::string& name, bool reuse) {
  scene_.solver = name;
  scene_.reuse = reuse;
  backend_ = make_backend(name, backend_params());
  ppe_full_setup_next_ = true;
}

double Simulation::choose_dt() const {
  if (scene_.step_mode == StepMode::fixed) return scene_.dt;
  double umax = 0.0;
  for (std::size_t i = 0; i < set_.velocity.size(); ++i)
    if (set_.kind[i] == Kind::fluid) umax = std::max(umax, set_.velocity[i].norm());
  // The speed is bounded below by the free-fall speed from the column top, sqrt(2 g h), which
  // the surge reaches: the first steps then scale with l0 like the later ones. (With only
  // u_max, a fine resolution starts at dt_max, and the number-density source, which removes the
  // whole density error in one step, kicks the surface particles by a fraction of l0 that does
  // not shrink with dt.)
  umax = std::max(umax, std::sqrt(2.0 * scene_.gravity * scene_.column_height));
  double dt = std::min(scene_.dt_max, scene_.courant * l0_ / umax);
  // The explicit viscosity is stable for dt < l0^2 / (2 d nu) (Koshizuka's diffusion number).
  if (scene_.viscosity > 0.0) dt = std::min(dt, 0.2 * l0_ * l0_ / scene_.viscosity);
  return dt;
}

StepInfo Simulation::step() {
  const auto t0 = Clock::now();
  double dt = choose_dt();
  if (scene_.step_mode == StepMode::fixed) {
    double umax = 0.0;
    for (std::size_t i = 0; i < set_.velocity.size(); ++i)
      if (set_.kind[i] == Kind::fluid) umax = std::max(umax, set_.velocity[i].norm());
    const double c = umax * dt / l0_;
    if (c > scene_.courant_limit)
      stop("step ", steps_ + 1, " (t = ", t_, " s): the fixed time step dt = ", dt,
           " s gives the Courant number ", c, " > ", scene_.courant_limit,
           ", beyond the stable limit; use time.step_mode = \"adaptive\" or dt <= ",
           scene_.courant_limit * l0_ / umax, " s");
  }
  const Snapshot before = snapshot();
  const bool valid_before = nbr_valid_;
  StepInfo info;
  for (int attempt = 0;; ++attempt) {
    try {
      info = scene_.walls == WallModel::mirror ? try_step_mirror(dt) : try_step(dt);
      info.retries = attempt;
      break;
    } catch (const pamg::Error& e) {
      // A library check failed (coincident particles, an empty PPE row): report the step.
      restore(before);
      stop("step ", steps_ + 1, " (t = ", t_, " s): ", e.what());
    } catch (const StopError& e) {
      // The adaptive step halves and retries a step that blew up (Courant number far beyond
      // the chosen one, non-finite values, a particle through a wall); the fifth failure stops.
      restore(before);
      nbr_valid_ = false;
      (void)valid_before;
      // A failed PPE is handled by ppe.on_failure, not by a shorter step.
      const bool retry = std::string_view(e.what()).find("PPE solve") == std::string_view::npos;
      if (scene_.step_mode == StepMode::fixed || !retry || attempt >= 4) throw;
      dt *= 0.5;
    }
  }
  if (scene_.reorder_every > 0 && steps_ % scene_.reorder_every == 0) {
    const auto perm = pp::spatial_order<2>(set_.position);
    pp::reorder(set_, perm);
    id_ = pp::permuted(id_, perm);
    n_ = pp::permuted(n_, perm);
    fluid_neighbors_ = pp::permuted(fluid_neighbors_, perm);
    nbr_valid_ = false;
  }
  info.seconds = since(t0);
  return info;
}

// Koshizuka & Oka (1996), the semi-implicit step: explicit gravity and viscosity give u*, r*;
// the PPE at r* gives P; the pressure gradient corrects velocity and position.
StepInfo Simulation::try_step(double dt) {
  StepInfo info;
  info.dt = dt;
  const index_t n = set_.size();
  auto& x = set_.position;
  auto& u = set_.velocity;
  const auto& kind = set_.kind;
  const double nu = scene_.viscosity;
  const Vec2 g(0.0, -scene_.gravity);

  // 1. Explicit part at r^n. The neighbour list of the last PPE (built at r* of the previous
  // step, which differs from r^n by the pressure correction only) serves the viscosity and the
  // collision test; the weight is recomputed at the current positions.
  auto ts = Clock::now();
  if (!nbr_valid_) search_.build(x, nbr_);
  info.search_seconds += since(ts);
  if (nu > 0.0) {
    std::vector<double> c(static_cast<std::size_t>(n)), lap(static_cast<std::size_t>(n));
    std::vector<Vec2> lu(static_cast<std::size_t>(n));
    for (int d = 0; d < 2; ++d) {
      for (index_t i = 0; i < n; ++i) c[i] = u[i][d];
      pp::mps_laplacian<2>(x, nbr_, p_laplacian_, c, lap);
      for (index_t i = 0; i < n; ++i) lu[i][d] = lap[i];
    }
#pragma omp parallel for schedule(static)
    for (index_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid) u[i] += dt * (g + nu * lu[i]);
  } else {
#pragma omp parallel for schedule(static)
    for (index_t i = 0; i < n; ++i)
      if (kind[i] == Kind::fluid) u[i] += dt * g;
  }
#pragma omp parallel for schedule(static)
  for (index_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid) x[i] += dt * u[i];
  if (scene_.collision_distance > 0.0) {
    const auto rep = pp::mps_collision<2>(
        x, u, kind, nbr_, {scene_.collision_distance * l0_, scene_.restitution, dt});
    info.collisions = rep.pairs;
    info.min_distance = rep.min_distance / l0_;
    info.closest_a = rep.min_i >= 0 ? id_[rep.min_i] : -1;
    info.closest_b = rep.min_j >= 0 ? id_[rep.min_j] : -1;
  }

  // 2. Number density and free surface at r*.
  ts = Clock::now();
  search_.build(x, nbr_);
  nbr_valid_ = true;
  info.search_seconds += since(ts);
  ts = Clock::now();
  n_ = pp::number_density<2>(x, nbr_, p_density_.re);
  const double near2 = std::pow(scene_.re_density * l0_, 2);
#pragma omp parallel for schedule(static)
  for (index_t i = 0; i < n; ++i) {
    int c = 0;
    if (kind[i] == Kind::fluid)
      for (index_t j : nbr_.of(i)) c += kind[j] == Kind::fluid && (x[j] - x[i]).squaredNorm() < near2;
    fluid_neighbors_[i] = c;
  }
  const auto roles = pp::ppe_roles(kind, n_, p_density_.n0, scene_.surface_beta);
  info.assembly_seconds += since(ts);

  // 3. The PPE.
  solve_ppe(x, u, kind, roles, {}, {}, dt, info);

  // 4. Pressure-gradient correction (the minimum-pressure gradient: repulsive only).
  std::vector<Vec2> grad(static_cast<std::size_t>(n));
  pp::mps_gradient<2>(x, nbr_, p_gradient_, set_.pressure, grad, pp::GradientVariant::minimum);
  correct(grad, Vec2::Zero(), dt, info);
  return info;
}

void Simulation::correct(const std::vector<Vec2>& grad, const Vec2& acceleration, double dt,
                         StepInfo& info) {
  auto& x = set_.position;
  auto& u = set_.velocity;
  const double rho = scene_.density;
  double umax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : umax)
  for (index_t i = 0; i < set_.size(); ++i) {
    if (set_.kind[i] != Kind::fluid) continue;
    const Vec2 du = -dt / rho * grad[i] + dt * acceleration;
    u[i] += du;
    x[i] += dt * du;
    umax = std::max(umax, u[i].norm());
  }
  info.courant = umax * dt / l0_;
  check_state(info);
  t_ += dt;
  ++steps_;
  last_dt_ = dt;
}

void Simulation::check_state(StepInfo& info) const {
  const auto& x = set_.position;
  const auto& u = set_.velocity;
  for (index_t i = 0; i < set_.size(); ++i)
    if (set_.kind[i] == Kind::fluid && (!x[i].allFinite() || !u[i].allFinite()))
      stop("step ", steps_ + 1, ": unstable: particle ", id_[i], " has a non-finite position or "
           "velocity after a step of dt = ", info.dt, " s");
  // A Courant number beyond the limit after the step means the step was too long for the
  // pressure impulse it produced: the adaptive mode redoes it shorter, the fixed mode stops.
  if (info.courant > scene_.courant_limit &&
      (scene_.step_mode == StepMode::fixed || info.courant > 2.5 * scene_.courant))
    stop("step ", steps_ + 1, " (t = ", t_, " s): unstable: the Courant number after the step is ",
         info.courant, " > ", scene_.courant_limit, " (dt = ", info.dt, " s is beyond the stable "
         "limit", scene_.step_mode == StepMode::fixed ? "; use time.step_mode = \"adaptive\" or a "
         "smaller time.dt)" : ")");
  const double w = scene_.tank_width, ceiling = 10.0 * scene_.wall_height;
  for (index_t i = 0; i < set_.size(); ++i) {
    if (set_.kind[i] != Kind::fluid) continue;
    if (x[i].x() < 0.0 || x[i].x() > w || x[i].y() < 0.0 || x[i].y() > ceiling)
      stop("step ", steps_ + 1, " (t = ", t_, " s): particle ", id_[i], " escaped the tank at (",
           x[i].x(), ", ", x[i].y(), ")");
  }
}

FrontSample Simulation::measure() const {
  // Front: the rightmost fluid particle with at least two fluid neighbours within re_density
  // (isolated splashes are not the surge front), plus half a spacing (the particle's extent).
  // Height: the highest such particle in the two columns next to the left wall.
  double front = 0.0, height = 0.0;
  for (index_t i = 0; i < set_.size(); ++i) {
    if (set_.kind[i] != Kind::fluid) continue;
    if (steps_ > 0 && fluid_neighbors_[i] < 2) continue;
    const Vec2& x = set_.position[i];
    front = std::max(front, x.x() + 0.5 * l0_);
    if (x.x() < 2.0 * l0_) height = std::max(height, x.y() + 0.5 * l0_);
  }
  const double a = scene_.column_width, g = scene_.gravity;
  FrontSample s;
  s.t = t_;
  s.T = t_ * std::sqrt(2.0 * g / a);
  s.Z = front / a;
  s.tau = t_ * std::sqrt(g / a);
  s.H = height / scene_.column_height;
  return s;
}

}  // namespace pamg::mps::dam_break
