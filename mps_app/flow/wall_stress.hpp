#pragma once
// The force and torque of the liquid on a set of wall polygons from the wall stresses
// (REFERENCE.md), t = -p n + mu (grad u + grad u^T) n (n: the wall's normal, into the liquid):
//   F = sum over the polygons of  integral t dS,   tau = integral ((x - c) x t) . e_axis dS,
// in 2D (segments; dS per unit depth, torque about z) and 3D alike. The drag of the cylinder
// (verify cylinder) and the torque on the stirred tank's impeller (tank/torque.hpp) use it.
//
// The wall values come from the liquid particles in front of each quadrature point x_w that
// can see it (line of sight through the polygon index), by weighted least squares, weight
// (1 - r/radius)^2:
//  - pressure: a quadratic fit p_j = a + b . (x_j - x_w) + (x_j - x_w)^T C (x_j - x_w), evaluated
//    at x_w (a linear one is biased by the curvature of p over the fit radius: wall_stress.cpp);
//    or, by pressure_fit, a linear fit or the nearest visible particle's pressure (on the tank's
//    thin blades the quadratic fit is wider than the blade: docs/history/tank-log.md, session 14);
//  - velocity: a quadratic fit of u_j - u_wall(x_w) without a constant term (no-slip: the
//    liquid moves with the wall at x_w), whose linear part is grad u at the wall.
// Quadrature: 2D: each segment cut into equal pieces under the spacing, one point at each
// midpoint; 3D: each polygon cut into triangles (a fan), each triangle by halving its longest
// edge until all edges are under the spacing, one point at each centroid. Either integrates a
// linear field exactly. Points not wetted (inside another solid, e.g. the part of a shaft inside
// the hub) or with too few visible particles for the fit are skipped and their area reported.
#include <functional>
#include <span>
#include <vector>

#include "pamg/particles/walls.hpp"

namespace pamg::mps::flow {

// How the wall pressure at a quadrature point is read from the liquid in front of it.
enum class PressureFit {
  quadratic,  // the weighted quadratic fit, evaluated at the wall (the default)
  linear,     // the weighted linear fit, evaluated at the wall
  nearest,    // the nearest visible particle's pressure (no extrapolation)
};

template <int D>
struct WallStressOptions {
  double radius = 0.0;     // of the fits (about the operators' radius, 3 l0)
  double spacing = 0.0;    // of the quadrature points (about l0)
  double density = 1.0;    // rho
  double viscosity = 0.0;  // kinematic nu (mu = rho nu)
  particles::Vec<D> centre = particles::Vec<D>::Zero();  // of the torque (3D: a point on the axis)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       // 3D only; 2D turns about z
  int min_points = 12;     // fewer visible particles in front: the point is skipped
  PressureFit pressure_fit = PressureFit::quadratic;
  // Whether a point (just in front of a polygon) is in the liquid; default: everywhere.
  std::function<bool(const particles::Vec<D>&)> wetted;
};

// What the liquid exerts ON the polygons, split into its parts, with what the quadrature covered.
template <int D>
struct WallStress {
  particles::Vec<D> force = particles::Vec<D>::Zero();
  particles::Vec<D> pressure_force = particles::Vec<D>::Zero();
  particles::Vec<D> viscous_force = particles::Vec<D>::Zero();
  double torque = 0.0;  // positive turns the polygons in the positive sense about the axis
  double pressure_torque = 0.0;
  double viscous_torque = 0.0;
  double area = 0.0;          // wetted area (2D: length) integrated
  double skipped_area = 0.0;  // area of points without enough particles in front
  double dry_area = 0.0;      // area of points not wetted (covered by another solid)
  long points = 0;            // quadrature points used
};

// x, u, p: the liquid particles (positions, velocities, pressures). Throws pamg::Error for
// sizes that disagree, a non-positive radius or spacing, or a polygon index out of range.
template <int D>
WallStress<D> wall_stress(const particles::Walls<D>& walls, std::span<const index_t> polygons,
                          std::span<const particles::Vec<D>> x, std::span<const particles::Vec<D>> u,
                          std::span<const double> p, const WallStressOptions<D>& o);

// The wall pressure at `point` (on a wall whose normal into the liquid is `normal`) by the same
// quadratic fit (a probe: the front and back points of a body, which may be vertices of the
// polygons). Returns false when too few visible particles are in front.
template <int D>
bool wall_pressure(const particles::Walls<D>& walls, const particles::Vec<D>& point, const particles::Vec<D>& normal,
                   std::span<const particles::Vec<D>> x, std::span<const double> p,
                   const WallStressOptions<D>& o, double& pressure);

}  // namespace pamg::mps::flow
