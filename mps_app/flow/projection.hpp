#pragma once
// The incompressible LSMPS projection step with mirror walls, in 2D and 3D (one template):
//   1. mirrors of the fluid over the wall polygons, visible neighbours (fluid + mirrors);
//   2. LSMPS type-A gradient and Laplacian coefficients;
//   3. implicit viscosity (I - dt nu L) u* = u^n, no-slip mirrors u_m = 2 u_wall - u_s (moving
//      walls: the body's velocity at the mirror's wall point), non-symmetric, via pamg::Backend;
//   4. pressure Poisson  -L p = -(rho/dt) div u* + gamma (rho/dt^2)(n - n0)/n0 (the density-
//      restoring term, flow/ppe_rows.hpp) with Neumann mirrors carrying the hydrostatic
//      part p_m = p_s + rho g.(x_m - x_s) (so du/dn = 0 holds with gravity) and, by default,
//      the no-slip wall's viscous term (x_m - x_s).mu lap u* (flow/wall_pressure.hpp), and free-surface
//      particles (number density below beta n0) fixed at the pressure of half a spacing of
//      fluid above them in the direction of gravity: a particle's centre sits l0/2 under the
//      surface it represents; rows without a positive diagonal are guarded (flow/ppe_rows.hpp);
//   5. u = u* - dt/rho grad p + dt g; x += dt u; optional shifting towards a uniform layout.
// Gravity enters with the pressure gradient, after the PPE: a column at rest is then an exact
// discrete steady state on a lattice (linear pressure, reproduced exactly by LSMPS and the
// mirrors), and what moves it is the layout and the surface alone.
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "pamg/backend.hpp"
#include "pamg/particles/lsmps.hpp"
#include "pamg/particles/mirrors.hpp"
#include "flow/conservative_gradient.hpp"
#include "flow/keep_rows.hpp"
#include "flow/wall_pressure.hpp"

namespace pamg::mps {
class CheckpointWriter;
class CheckpointReader;
}  // namespace pamg::mps

namespace pamg::mps::flow {

template <int D>
using Vec = particles::Vec<D>;

template <int D>
struct FlowParams {
  double spacing = 0.0;          // l0 (required)
  double radius = 3.1;           // re in l0
  double rho = 1000.0;
  double nu = 1e-6;
  Vec<D> gravity = Vec<D>::Zero();
  double dt = 0.0;               // required
  bool free_surface = true;      // false: every fluid particle is an unknown of the PPE (closed
                                 // or inflow/outflow domains set their own Dirichlet particles)
  double surface_beta = 0.9;     // surface where n_i < beta n0 (weight sum with mirrors)
  double shifting = 0.0;         // Xu et al. 2009 coefficient beta (0: off)
  double shifting_limit = 0.0;   // largest shift of a particle in one step, in l0 (0: no limit)
  double density_relaxation = 0.0;  // gamma of the PPE's density term (flow/ppe_rows.hpp):
                                 // the fraction of the number-density error restored per step.
                                 // Off by default: with mirrors n != n0 on a lattice at 3D
                                 // corners and plate tips, so it moves states that are exact
                                 // without it (docs/verification.md)
  bool closed_volume = true;     // without a free surface: the walls fix the volume (a closed
                                 // tank, its pressure fixed at one reference particle), so the
                                 // density term's mean is removed; false: an outflow (verify
                                 // cylinder) lets the volume change and the mean is kept
  bool consistent_source = false;  // without a free surface and with one pinned particle (the
                                 // outlet, else particle 0): the PPE's source shifted by the
                                 // constant that makes the all-Neumann system consistent, so no
                                 // point sink at the pinned particle (flow/consistent_source.hpp;
                                 // a second solve a step). Off: the remainder leaves through it
  bool ppe_guard = true;         // replace PPE rows without a positive diagonal (corners) by the
                                 // MPS row; false: throw naming the particle
  double ppe_guard_ratio = 0.0;  // also rows whose diagonal is below this of the sum of |c_ij|
                                 // (flow/ppe_rows.hpp; 0: only non-positive diagonals)
  particles::VelocityBc wall_bc = particles::VelocityBc::no_slip;
  // The PPE's and the pressure gradient's mirror pressures (flow/wall_pressure.hpp): hydrostatic
  // dp/dn = rho g.n, or viscous (the no-slip wall's consistent grad p = rho g + mu lap u, with
  // lap u = -curl curl u from u*; no-slip walls only; a moving wall's acceleration is in
  // neither). Viscous is the default: verify cylinder's C_D error at 16 across fell from
  // +5.9 % to +1.0 % with it (docs/verification.md); a column at rest (u = 0) is the same.
  WallPressure wall_pressure = WallPressure::viscous;
  bool line_of_sight = true;      // false: the plain mirror method (for the stress cases)
  bool wall_guard = false;        // true: a particle whose move crosses a wall polygon is put back
                                 // in front of it (particles/wall_guard.hpp; verify corner)
  bool incremental = false;       // incremental pressure correction (Goda 1979): the viscous
                                 // step takes -dt/rho grad p^n, the PPE solves for the increment
                                 // phi (p^{n+1} = p^n + phi) and u = u* - dt/rho grad phi. Its
                                 // steady state is the discrete Stokes flow whatever dt; the
                                 // default (false: the plain projection) has a steady state with a
                                 // sqrt(nu dt) pressure layer at the walls, from dp/dn = 0, which
                                 // took most of a broadside plate's pressure (docs/tank.md).
                                 // The increment's mirrors are plain Neumann: wall_pressure
                                 // does not apply to it
  double pressure_keep = 1.0;     // incremental only: the fraction theta of p^n the step keeps
                                 // (p^{n+1} = theta p^n + phi, the predictor takes theta grad p^n).
                                 // 1: the plain incremental step, whose fixed point is the
                                 // unstabilised collocated Stokes system (div u = 0 exactly); 0:
                                 // the plain projection. In between, its fixed point has
                                 // div u = (1 - theta) dt/rho (L - D G) p: a pressure-stabilised
                                 // (Brezzi-Pitkaranta-like) Stokes system, the wide Laplacian
                                 // minus the divergence of the gradient damping the pressure
                                 // modes that cut neighbourhoods leave (docs/tank.md, session 10).
                                 // In [0, 1]
  KeepRows pressure_keep_rows = KeepRows::all;  // incremental only: where pressure_keep applies
                                 // (flow/keep_rows.hpp): every row (all, the step as before), or
                                 // only the rows near the (moving) walls, theta = 1 elsewhere. Then
                                 // the predictor takes grad(theta p^n) of the field theta_j p^n_j
                                 // (not theta_i grad p^n: at the fixed point phi = (1 - theta) p, so
                                 // grad phi + grad(theta p) = grad p whatever theta's jumps), and the
                                 // stabilising term is dt/rho (L - D G)((1 - theta) p): only where
                                 // theta < 1 and next to it (docs/tank.md, session 13)
  double pressure_keep_distance = 0.0;  // those rows: within this many l0 of the walls; 0: every row
                                 // that sees one of their mirrors (within the radius). >= 0
  bool consistent_increment = false;  // incremental only: the increment's mirrors carry (1 - theta)
                                 // of p^n's mirror constants (hydrostatic and viscous wall terms)
                                 // instead of plain Neumann ones. At the fixed point phi =
                                 // (1 - theta) p, so grad phi = (1 - theta) grad p with p's wall
                                 // closure: the momentum balance nu L u* = grad p / rho then holds
                                 // with that closure whatever theta, and the stabilising term is
                                 // (1 - theta) dt/rho (L - D G) p with the same closure in L and G
                                 // (no dp/dn = 0 layer of weight 1 - theta). theta = 1: the same
                                 // step either way (docs/tank.md, session 11)
  double pressure_stabilisation = 0.0;  // incremental only: epsilon in l0^2 / mu. The PPE's source
                                 // is that of div u* - s with s = epsilon l0^2/mu (L p^n) (p^n's wall
                                 // closure), so the fixed point (phi = 0) is nu L u = grad p / rho,
                                 // div u = s: a pressure-stabilised Stokes system whose coefficient
                                 // does not depend on the pseudo time step, and whose momentum
                                 // balance has no Neumann layer. A pressure mode that D G does not
                                 // see is damped by 1 - epsilon (l0^2 / nu) / dt a step, as theta
                                 // = 1 - that would (docs/tank.md, session 11). 0: none. >= 0
  bool stabilisation_interior = false;  // s = 0 in the rows that see a wall mirror (the term only
                                 // away from the walls, where the closure's error is)
  bool stabilisation_difference = false;  // s = epsilon l0^2/mu (L - D G) p^n (the wide Laplacian
                                 // minus the divergence of the gradient, mirrors of G p^n carrying
                                 // their source's value): zero for a linear p whatever the wall
                                 // closure, where L p^n alone is not zero next to a wall
  // The pressure gradient of the predictor and the correction (flow/conservative_gradient.hpp):
  // LSMPS's difference form (the default, the step as before), or the central antisymmetric pair
  // form, exact for a linear pressure, whose liquid pairs add no force and no moment (closed
  // domains only: free_surface false). The PPE keeps the LSMPS Laplacian and divergence
  // (docs/history/tank-log.md, session 16)
  PressureForce pressure_force = PressureForce::lsmps;
  std::string backend = "pa-amg";
  double tolerance = 1e-8;
  bool fixed_cycle_coefficients = false;  // PA-AMG backends: the K-cycle's inner coefficients fixed
                                 // once per setup (pamg::CycleParams::fixed_coefficients), a linear
                                 // preconditioner for the BiCGSTAB of both solves; the adaptive
                                 // cycle (false) took 500 iterations on the tank's 2e5 PPE where the
                                 // fixed one took 15 (docs/tank.md, "The 2×10⁵ study")
};

struct FlowStepInfo {
  long long mirrors = 0;
  long long surface = 0;
  long long guarded = 0;         // PPE rows replaced by the diagonal guard
  double density_error = 0.0;    // max |n - n0|/n0 over the particles away from the surface
  long long put_back = 0;        // particles the wall guard put back (FlowParams::wall_guard)
  int viscous_iterations = 0;    // summed over the components
  int ppe_iterations = 0;
  double viscous_seconds = 0.0;  // setup + solves
  double ppe_seconds = 0.0;
  double seconds = 0.0;          // the whole step
  long long kept_rows = 0;       // rows whose theta is below 1 (FlowParams::pressure_keep_rows)
  double source_shift = 0.0;     // FlowParams::consistent_source: the constant c taken off the source
  int conservative_iterations = 0;  // PressureForce::conservative: the pair weights' solve (0: reused,
                                 // the layout and the walls as at the last step)
};

template <int D>
class FlowSolver {
 public:
  // walls must outlive the solver; move them with walls.advance() and call walls_moved().
  FlowSolver(const particles::Walls<D>& walls, const FlowParams<D>& params, std::vector<Vec<D>> x,
             std::vector<Vec<D>> u);

  FlowStepInfo step();
  void walls_moved() {
    mirrors_.update();
    conservative_x_.clear();
  }

  double time() const { return t_; }
  long long steps() const { return steps_; }
  const std::vector<Vec<D>>& positions() const { return x_; }
  const std::vector<Vec<D>>& velocities() const { return u_; }
  const std::vector<double>& pressures() const { return p_; }
  const std::vector<std::uint8_t>& surface() const { return surface_; }
  double n0() const { return n0_; }
  // The PPE rows the diagonal guard replaced in the last step (particle indices).
  const std::vector<index_t>& guarded() const { return guarded_; }
  const FlowParams<D>& params() const { return params_; }
  // PressureForce::conservative: the last step's pair weights (empty otherwise).
  const ConservativeGradient<D>& conservative_weights() const { return conservative_; }
  // The last step's theta per row (FlowParams::pressure_keep_rows); empty when it is the scalar
  // pressure_keep in every row.
  const std::vector<double>& pressure_keep_field() const { return keep_; }
  // The kept pressure fraction and the stabilisation of the steps from now on (a continuation:
  // converge with a strong damping, then weaken it from that state); checked as by the
  // constructor (pamg::Error when out of range).
  void set_stabilisation(double pressure_keep, double pressure_stabilisation);

  // Fluid particles fixed by the caller (inflow: prescribed velocity; they are moved by it and
  // are Dirichlet rows of the viscous solve); empty = none.
  void set_prescribed(std::vector<std::uint8_t> prescribed) { prescribed_ = std::move(prescribed); }
  // Fluid particles whose pressure is fixed at 0 (an outflow), in addition to the surface.
  void set_pressure_outlet(std::vector<std::uint8_t> outlet) { outlet_ = std::move(outlet); }
  // The outlet particles' pressures (by particle index; empty: 0): an exact field prescribed on
  // an outer shell whose pressure is not constant (verify rotating-disk --broadside).
  void set_pressure_outlet_values(std::vector<double> p) { outlet_p_ = std::move(p); }
  // Replaces the particle arrays (after the caller inserted or removed particles). Without p
  // the pressures are kept by index (only the next solve's initial guess).
  void reset_particles(std::vector<Vec<D>> x, std::vector<Vec<D>> u);
  void reset_particles(std::vector<Vec<D>> x, std::vector<Vec<D>> u, std::vector<double> p);
  // The last step's predicted velocity u* (after the viscous solve, before the projection), at
  // the positions before the move. It is the field that satisfies the no-slip condition through
  // the mirrors: the projection then adds -dt grad p / rho, which has a tangential part at the
  // wall (an O(dt) slip). Wall shear stresses are taken from it (verify cylinder).
  const std::vector<Vec<D>>& predicted() const { return ustar_; }
  const std::vector<Vec<D>>& predicted_positions() const { return xstar_; }
  // Checkpoints (flow/checkpoint.cpp): the state the next step reads; load_state needs a solver
  // built for the same particle count (pamg::Error naming the file otherwise).
  void save_state(CheckpointWriter& w) const;
  void load_state(CheckpointReader& r);
  // Called with every linear system of a step just before it is solved ("viscous_x",
  // "viscous_y", "viscous_z" in 3D, then "pressure"): studies that solve the same systems with
  // other solvers (the tank's --dump-systems). Empty: none.
  using SystemObserver = std::function<void(const std::string& name, const CsrMatrix& a, std::span<const double> rhs)>;
  void set_system_observer(SystemObserver f) { observer_ = std::move(f); }

 private:
  particles::MirrorWalls<D> mirrors_;
  FlowParams<D> params_;
  std::vector<Vec<D>> x_, u_, ustar_, xstar_;
  std::vector<double> p_, outlet_p_, keep_;
  std::vector<std::uint8_t> surface_, prescribed_, outlet_;
  double n0_ = 0.0, lambda0_ = 0.0;
  std::vector<index_t> guarded_;
  double t_ = 0.0;
  long long steps_ = 0;
  particles::NeighborSearch<D> search_;
  std::unique_ptr<Backend> viscous_solver_, ppe_solver_;
  SystemObserver observer_;
  // PressureForce::conservative: the weights and the layout they were made on (a frozen layout
  // reuses them; walls_moved() and any move of a particle make them again).
  ConservativeGradient<D> conservative_;
  std::vector<Vec<D>> conservative_x_;
};

}  // namespace pamg::mps::flow
