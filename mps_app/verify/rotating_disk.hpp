#pragma once
// `verify rotating-disk`: a thin disk (or a sphere) of radius a turning at Omega about z in
// liquid, at Re = Omega a^2 / nu <= 1, against the exact Stokes fields (issue 10: the stirred
// tank's impeller is a thin turning disk with blades, and its torque came out low).
//  - disk of zero thickness (Jeffery 1915; Lamb, Hydrodynamics, art. 339): in oblate spheroidal
//    coordinates r = a sqrt((1 + l^2)(1 - m^2)), z = a l m,
//      u_phi = Omega r (2/pi) (arccot l - l / (1 + l^2)),   torque (both faces) 32/3 mu Omega a^3;
//  - sphere: u_phi = Omega a^3 r / R^3,   torque 8 pi mu Omega a^3;
//  - `broadside`: the thin disk turned edge-up (in the plane x = 0) turning about z, a diameter:
//    its faces push the liquid normally, as the tank's blades do; torque 32/3 mu Omega a^3 again,
//    all of it pressure on a disk of zero thickness (verify/rotating_disk_broadside.cpp). The
//    exact pressure is not constant there: the outer shell's pressure is prescribed too.
// The liquid is a ball of lattice particles round the body; beyond R_out the exact field is
// prescribed (Dirichlet rows of the viscous solve, pressure 0: the exact pressure is constant),
// so the discrete steady state should be the exact field and the torque its exact value. The
// run starts from the exact field and steps with dt of the order of a^2/nu, so a few implicit
// steps reach the discrete steady state. What it separates:
//  - flow error next to the thin turning wall: u_phi / (Omega r) against the exact f in bands of
//    the distance (l for the disk, R/a - 1 for the sphere), and the largest u_phi / (Omega r);
//  - the torque fit (flow/wall_stress.hpp): the same fit on the exact field at the same
//    particles, against the exact torque;
//  - the time stepping: `moving` lets the particles move with the flow and turns the body's
//    polygons by Omega dt a step (as the tank does); otherwise the particles are put back on
//    their lattice after every step (unsteady Stokes, no advection) and the polygons stay.
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace pamg::mps::verify {

struct RotatingDiskParams {
  bool sphere = false;      // false: the thin disk
  bool broadside = false;   // the disk in the plane x = 0, turning about z (a diameter)
  double resolution = 3.0;  // a / l0
  double thickness = 0.15;  // disk thickness, in l0 (the tank's disk: 0.15-0.2 l0)
  int sides = 24;           // disk: facets of the rim; sphere: meridians (and sides/2 bands)
  double outer = 2.5;       // R_out / a: the exact field is prescribed beyond
  double reynolds = 0.1;    // Omega a^2 / nu
  double dt = 0.5;          // in a^2 / nu
  int steps = 6;
  bool moving = false;      // particles move, polygons turn (see above)
  bool from_rest = false;   // start with the liquid inside R_out at rest
  double shifting = 0.0;    // Xu coefficient (0: off)
  double shifting_limit = 0.1;  // largest shift a step, in l0 (the tank's)
  double clearance = 0.4;   // particles kept this far (in l0) from the body
  double radius = 3.1;      // re in l0
  double fit_radius = 3.1;  // of the wall-stress fits, in l0
  bool stress_from_predicted = true;  // the torque from u* (false: the projected u)
  bool incremental = false;  // the flow solver's incremental pressure correction
  double pressure_keep = 1.0;  // its kept pressure fraction theta (FlowParams::pressure_keep; < 1 needs incremental)
  bool consistent_increment = false;  // FlowParams::consistent_increment (needs incremental)
  double stabilisation = 0.0;  // FlowParams::pressure_stabilisation, l0^2 / mu (needs incremental)
  bool stabilisation_interior = false;  // FlowParams::stabilisation_interior
  bool stabilisation_difference = false;  // FlowParams::stabilisation_difference
  double dt_l0 = 0.0;       // > 0: the time step in l0^2 / nu instead of dt (the tank's pseudo-time unit)
  bool hydrostatic_wall = false;  // the mirrors' pressure p_m = p_s (no viscous wall term)
  // The march as a fixed-point solve (session 12, the stabilisation's error against its damping):
  int anderson_depth = 0;          // > 0: Anderson acceleration of this depth (flow/anderson.hpp)
  double residual_tolerance = 0.0;  // > 0: stop when the weighted |step(s) - s| fell below this
                                   // fraction of the first step's (the tank's quasi_static rule)
  int start_steps = 0;             // > 0: a continuation, the first start_steps steps with
  double start_pressure_keep = -1.0;   // this theta (< 0: pressure_keep) and
  double start_stabilisation = -1.0;   // this epsilon (< 0: stabilisation), then the run's values
  std::string backend = "pa-amg";
};

struct RotatingDiskBand {
  double from = 0.0, to = 0.0;  // distance band (l for the disk, R/a - 1 for the sphere)
  long long count = 0;
  double measured = 0.0;        // mean u_phi / (Omega r) of the particles in the band
  double exact = 0.0;           // mean of the exact f over the same particles
  double rms = 0.0;             // RMS of (u_phi - exact u_phi) / (Omega a)
};

// One step of the march (history_a<K>.csv): the torques over the exact one.
struct RotatingDiskStep {
  int step = 0;
  double pressure_keep = 1.0, stabilisation = 0.0;  // the step's
  double shell[2] = {0.0, 0.0};  // through R = 1.5 a, 2 a
  double wall = 0.0;             // the wall fit
  double max_change = 0.0, growth = 0.0;
  double residual = 0.0;         // weighted |step(s) - s| over the first step's
};

struct RotatingDiskResult {
  long long particles = 0, prescribed = 0, mirrors = 0, inside = 0;
  double l0 = 0.0, dt = 0.0, mu = 0.0;
  double torque_exact = 0.0;           // 32/3 mu Omega a^3 or 8 pi mu Omega a^3
  double torque_flow = 0.0;            // drive torque from the computed field
  double torque_flow_pressure = 0.0;   // its pressure part
  double torque_fit_exact = 0.0;       // the same fit on the exact field at the same particles
  double torque_fit_exact_pressure = 0.0;  // its pressure part (the exact field's pressure)
  double torque_exact_pressure = 0.0;  // the exact pressure part (disk about z: 0; broadside: all)
  double torque_shells[2] = {0.0, 0.0};  // through spheres of R = 1.5 a and 2 a (interior fits)
  double torque_shells_exact[2] = {0.0, 0.0};  // the same on the exact field (the route's own error)
  double torque_rim = 0.0;             // flow torque on the rim facets alone (disk)
  double max_ratio = 0.0;              // largest u_phi / (Omega r) (> 1: faster than the body)
  double field_error = 0.0;            // RMS (u - u_exact) / (Omega a) inside R_out
  double max_change = 0.0;             // last step's largest |du| / (Omega a): 0 when steady
  double growth = 0.0;                 // last max_change over the one before (the march's slowest mode)
  RotatingDiskBand bands[4];
  double seconds = 0.0;
  int steps = 0;
  double residual = 0.0;               // the last step's (RotatingDiskStep::residual)
  bool converged = false;              // residual_tolerance met
  long anderson_restarts = 0, anderson_dropped = 0;
  std::vector<RotatingDiskStep> history;
};

RotatingDiskResult run_rotating_disk(const RotatingDiskParams& p);

// Jeffery's broadside disk: in the plane x = 0, radius a, turning at omega about z, viscosity mu.
struct BroadsideDiskField {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  double p = 0.0;  // 0 at infinity
};
BroadsideDiskField broadside_disk_field(const Eigen::Vector3d& x, double a, double omega, double mu);

// The exact fields (Omega = a = 1 scale out): f = u_phi / (Omega r) at (r, z) for a body of radius a.
double disk_rotation_factor(double r, double z, double a);    // Jeffery's thin disk
double disk_spheroidal_lambda(double r, double z, double a);  // its l
double sphere_rotation_factor(double r, double z, double a);  // (a/R)^3 outside, 1 inside

}  // namespace pamg::mps::verify
