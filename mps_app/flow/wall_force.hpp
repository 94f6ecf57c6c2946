#pragma once
// The force the walls exert on the liquid as the discretised momentum equation of the flow step
// sees it (issue 10: the impeller's torque from the wall, pressure and viscous parts apart).
//
// In a liquid particle i the step's pressure gradient and viscous Laplacian are sums over its
// neighbours j, liquid particles and mirrors of the wall polygons (flow/projection.hpp):
//   (G p)_i = sum_j g_ij (p_j - p_i),   (L u)_i = sum_j l_ij (u_j - u_i).
// Each term is split by what j is: a liquid particle, or a mirror, whose term goes to the
// polygons it is seen through (mirrors.hpp: one for a face mirror, two for face-of-face, those
// round an edge or a vertex; each takes the term's part along its normal, flow/wall_force.cpp). The wall's force on the liquid through polygon q is
//   F_q = sum_i V [ -sum_{j mirror of q} g_ij (p_j - p_i) + mu sum_{j mirror of q} l_ij (u*_j - u*_i) ],
// its pressure part from the gradient and its viscous part from the Laplacian by construction;
// the moment is taken at x_i. With the liquid-liquid terms and gravity added, the sum is the
// particles' rho V du/dt of the step: zero at a converged frozen state (tank/quasi_static.hpp),
// so the walls' moments plus the liquid-liquid terms' moment vanish there (the residue reports
// how far). The liquid-liquid terms do not cancel in pairs (g_ij != -g_ji in LSMPS), so their
// moment is not zero: it is reported, not hidden.
//
// The difference form gives a constant pressure no term at all: with Neumann mirrors (p_m = p_s
// up to the wall term) the mirrors' pressure terms hold only p's variation along the wall, and
// the wall's pressure force sits in the liquid-liquid terms that do not cancel. So the split is
// also made in the symmetric form, the same operator written
//   (G p)_i = sum_j g_ij (p_j + p_i) - 2 p_i sum_j g_ij,
// whose pair terms with a mirror carry the wall's pressure (a flat wall on a lattice with p = p0:
// p0 A n exactly) and whose liquid pairs cancel where g_ji = -g_ij; the last (self) term is zero
// where a particle's neighbourhood (with its mirrors) is balanced. The polygons' terms of a unit
// constant pressure are kept too: what the arbitrary pressure level adds to them.
//
// The mirror values are the step's at its fixed point (an incremental step, p^{n+1} = theta p^n +
// phi with phi = (1 - theta) p): p_m = p_s + w_s c_m, c_m the mirror constant of p^n (hydrostatic,
// plus the no-slip wall's viscous term from u^n under WallPressure::viscous), w_s = theta_s, or 1
// with consistent_increment; the plain projection's: p_m = p_s + c_m, its viscous term from u*.
// Velocities: u_m from u* by the wall condition (no-slip: 2 u_wall - u*_s). The Laplacian is the
// step's after its diagonal guard (flow/ppe_rows.hpp). Only a closed domain (no free surface).
// With FlowParams::pressure_force = conservative the pressure terms take the step's pair weights
// (flow/conservative_gradient.hpp) for g: the step's operator is then the symmetric form itself,
// its liquid pairs cancel in force and moment and its self terms vanish (to the weights' residual).
#include <span>
#include <vector>

#include "flow/projection.hpp"

namespace pamg::mps::flow {

struct ForceAndMoment {
  Vec<3> pressure_force = Vec<3>::Zero(), viscous_force = Vec<3>::Zero();
  Vec<3> pressure_moment = Vec<3>::Zero(), viscous_moment = Vec<3>::Zero();  // about the origin
  void add(const ForceAndMoment& o, double share = 1.0);
};

struct WallForceSplit {
  std::vector<ForceAndMoment> polygon;  // per wall polygon: the walls' force on the liquid through it
  ForceAndMoment liquid;                // the liquid-liquid terms
  // The symmetric form's pressure terms (pressure_force / pressure_moment only): per polygon, of
  // the liquid pairs, the self terms, and per polygon those of a unit constant pressure.
  std::vector<ForceAndMoment> polygon_symmetric, polygon_unit;
  ForceAndMoment liquid_symmetric, self_symmetric;
  // Per polygon, the viscous terms of its body's rigid motion v_b(x) (velocity_at over the whole
  // layout; its mirrors 2 v_b(x_wall) - v_b(x_s)): the Laplacian form's traction mu du/dn is the
  // stress's only on a wall at rest, so the viscous part in the body's frame is viscous minus this
  // (viscous_force / viscous_moment only; zero on walls at rest).
  std::vector<ForceAndMoment> polygon_rigid;
  // The same polygons' terms with their moments taken at x_i's projection on the polygon's plane
  // (the wall, not l0/2 to 3 l0 in front of it): the symmetric pressure terms, the viscous terms
  // and the rigid motion's viscous terms. A radial viscous force on a thin blade, at x_i a distance
  // d off the blade's plane, has a moment d F about the axis that the wall's point has not.
  std::vector<ForceAndMoment> polygon_at_wall, polygon_rigid_at_wall;
  Vec<3> gravity_force = Vec<3>::Zero(), gravity_moment = Vec<3>::Zero();
  // Per particle (V times): the mirrors' terms and the liquid's, of -G p and of mu L u*; their
  // sums are the step's operators (the tests check it).
  std::vector<Vec<3>> wall_pressure, wall_viscous, liquid_pressure, liquid_viscous;
  long long mirrors = 0, guarded = 0;
};

// x: the layout; u: u^n (the incremental closure's viscous wall term, and the plain step's u*
// when ustar is empty); ustar: the predicted velocity of the last step; p: the pressure;
// volume: of one particle (l0^3); conservative_pairs (pressure_force conservative only): the
// step's weights on this layout (FlowSolver::conservative_weights().pair, the same stencil), or
// empty: solved for here (flow/conservative_gradient.hpp). Throws pamg::Error for sizes that
// disagree (the weights' too) or a free surface.
WallForceSplit wall_force_split(const particles::Walls<3>& walls, const FlowParams<3>& params,
                                std::span<const Vec<3>> x, std::span<const Vec<3>> u,
                                std::span<const Vec<3>> ustar, std::span<const double> p, double volume,
                                std::span<const Vec<3>> conservative_pairs = {});

// The moment about the axis through `centre` of a force F with moment M about the origin.
double axial_moment(const Vec<3>& force, const Vec<3>& moment, const Vec<3>& centre, const Vec<3>& axis);

}  // namespace pamg::mps::flow
