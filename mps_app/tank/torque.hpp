#pragma once
// The torque of the liquid on a set of wall polygons (the impeller and its shaft) from the wall
// stresses, t = -p n + mu (grad u + grad u^T) n (n: the wall's normal, into the liquid), and the
// power number that stirred-tank work validates against (REFERENCE.md):
//   tau = sum over the polygons of  integral ((x - c) x t) . e_axis dS,
//   P = 2 pi N tau_drive,  Np = P / (rho N^3 D^5).
//
// Computed by flow::wall_stress (flow/wall_stress.hpp), which this forwards to.
// The wall values come from the liquid particles in front of each quadrature point x_w that
// can see it (line of sight through the polygon index), by weighted least squares, weight
// (1 - r/radius)^2:
//  - pressure: a quadratic fit p_j = a + b . (x_j - x_w) + (x_j - x_w)^T C (x_j - x_w),
//    evaluated at x_w (TorqueOptions::pressure_fit: or linear, or the nearest particle's);
//  - velocity: a quadratic fit of u_j - u_wall(x_w) without a constant term (no-slip: the
//    liquid moves with the wall at x_w), whose linear part is grad u at the wall.
// Quadrature: each polygon is cut into triangles (a fan), each triangle by halving its longest
// edge until all edges are under the spacing, one point at each centroid, so a linear field is
// integrated exactly. Points not wetted (inside another solid, e.g. the part of the
// shaft inside the hub) or with too few visible particles for the fit are skipped and their
// area reported.
#include <functional>
#include <span>
#include <vector>

#include "flow/wall_stress.hpp"
#include "pamg/particles/walls.hpp"

namespace pamg::mps::tank {

namespace pp = pamg::particles;

// The fits' radius, the quadrature spacing, rho, nu, a point on the axis, the axis and the
// wetted test: the wall stresses' options (3D).
using TorqueOptions = flow::WallStressOptions<3>;

// Torque of the liquid ON the polygons about the axis (its sign: positive turns them in the
// positive sense about `axis`), split into its parts, with what the quadrature covered.
struct Torque {
  double total = 0.0;
  double pressure = 0.0;
  double viscous = 0.0;
  double area = 0.0;          // wetted area integrated
  double skipped_area = 0.0;  // area of points without enough particles in front
  double dry_area = 0.0;      // area of points not wetted (covered by another solid)
  long points = 0;            // quadrature points used
};

// x, u, p: the liquid particles (positions, velocities, pressures). Throws pamg::Error for
// sizes that disagree, a non-positive radius or spacing, or a polygon index out of range.
Torque wall_torque(const pp::Walls<3>& walls, std::span<const index_t> polygons, std::span<const pp::Vec<3>> x,
                   std::span<const pp::Vec<3>> u, std::span<const double> p, const TorqueOptions& o);

// P = 2 pi N tau (tau: the torque that drives the impeller, minus the liquid's torque on it).
double power(double speed_rev_per_s, double drive_torque);
// Np = P / (rho N^3 D^5).
double power_number(double power, double density, double speed_rev_per_s, double diameter);

// The stop rule: steady once the torque has changed less than `tolerance` (a fraction of its
// value now) over the last revolution. A particle run's torque jitters from step to step (a few
// per cent), so "the torque" is its mean over the last `window` revolutions, compared with the
// mean over the same window one revolution earlier (the same blade-baffle phases). Feed it
// (revolutions, torque) as the run goes.
class SteadyTorque {
 public:
  explicit SteadyTorque(double tolerance, double window = 0.25);
  void add(double revolutions, double torque);
  // Relative change over the last revolution (infinity before 1 + window revolutions).
  double change() const;
  bool steady() const { return change() < tolerance_; }

 private:
  double mean(double from, double to) const;  // of the records with from < rev <= to

  double tolerance_, window_;
  std::vector<double> rev_, torque_;
};

}  // namespace pamg::mps::tank
