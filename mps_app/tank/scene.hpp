#pragma once
// The stirred-tank scene: a flat-bottomed cylindrical tank with four baffles, stirred by a
// six-blade Rushton turbine (REFERENCE.md, "Stirred tank"). Every size is a ratio to the tank
// diameter T or the impeller diameter D, as the standard geometry is written, so that the
// proportions are explicit; a TOML scene file overrides the defaults (load_scene) and
// validate() refuses what cannot be built or run (naming the key).
#include <string>

namespace pamg::mps::tank {

// What closes the liquid at z = H. lid: a flat no-slip wall; slip: a flat stress-free plane
// (a free surface that does not deform, enough at Re = 1).
enum class Top { lid, slip };
std::string to_string(Top t);

struct Scene {
  // [geometry]
  double tank_diameter = 1.0;      // T (m)
  double liquid_height = 1.0;      // H / T
  int tank_sides = 48;             // facets of the tank's cylinder
  int baffles = 4;                 // equally spaced, against the wall, bottom to top
  double baffle_width = 0.1;       // / T
  double baffle_thickness = 0.01;  // / T
  double impeller_diameter = 1.0 / 3.0;  // D / T
  double clearance = 1.0 / 3.0;          // C / T: the disk's mid-plane above the bottom
  double disk_diameter = 0.75;           // / D
  double disk_thickness = 0.02;          // / D
  int disk_sides = 24;
  int blades = 6;
  double blade_height = 0.2;      // / D (vertical)
  double blade_length = 0.25;     // / D (radial, centred on the disk's rim)
  double blade_thickness = 0.02;  // / D
  double hub_diameter = 0.25;     // / D
  double hub_height = 0.25;       // / D, centred on the disk
  int hub_sides = 12;
  double shaft_diameter = 0.1;    // / D, from the hub to the top
  int shaft_sides = 12;
  Top top = Top::lid;
  // [fluid]
  double density = 1000.0;  // rho (kg/m^3)
  double speed = 1.0;       // N (rev/s)
  double reynolds = 1.0;    // Re = N D^2 / nu: sets the viscosity; laminar: (0, 10]
  // [particles]
  int particles = 30000;    // fluid particles (about): sets the spacing l0
  double radius = 3.1;      // operator radius in l0
  double shifting = 0.04;   // Xu et al. 2009 shifting coefficient beta (0: off)
  double shifting_limit = 0.1;  // largest shift of a particle in one step, in l0 (0: no limit)
  double density_relaxation = 0.01;  // gamma of the PPE's number-density term (flow/ppe_rows.hpp)
  // The moving run's initial particles: "lattice" (fill_liquid, offset 0.5) or "conforming" (the
  // quasi-static run's rule, quasi_static.lattice_offset and .fill_min_spacing): the lattice fill
  // leaves the blades' faces almost bare below 3e4 (docs/tank.md, session 14, blade14).
  std::string fill = "lattice";
  // [run]
  double revolutions = 5.0;        // at most; the run stops earlier when the torque is steady
  double steady_tolerance = 0.01;  // steady: the torque's mean over the last quarter revolution
                                   // changed less than this fraction over one revolution
  double courant = 0.5;            // dt = courant l0 / (pi N D), the blade tip speed
  // [solver]
  // The flow solver (mps_app/flow/) takes one backend for both solves today: the two keys must
  // name the same one until it takes two.
  std::string pressure_solver = "pa-amg";
  std::string viscosity_solver = "pa-amg";
  double tolerance = 1.0e-8;
  // The K-cycle of the PA-AMG backends (solver.cycle_coefficients): "adaptive" (the inner
  // iterations' coefficients computed at each visit) or "fixed" (once per setup: a linear
  // preconditioner, flow/projection.hpp FlowParams::fixed_cycle_coefficients; docs/tank.md).
  std::string cycle_coefficients = "fixed";
  // The flow solver's incremental pressure correction (flow/projection.hpp FlowParams::incremental):
  // the plain projection carries half a broadside plate's torque; the incremental one was not steady in the tank (docs/tank.md).
  bool incremental_pressure = false;
  // Session 13 (FlowParams::pressure_keep, theta, in the moving run): the incremental step keeps
  // theta p^n, the weak stabilisation that converges the frozen march (quasi_static.pressure_keep,
  // docs/tank.md, session 12). 1 (the default): the step as before. < 1 needs
  // incremental_pressure = true; the quasi-static run takes quasi_static.pressure_keep instead.
  double pressure_keep = 1.0;
  // Session 14 (solver.pressure_anchor): how the moving run fixes the closed tank's pressure
  // constant. "particle" (the default): at one particle, the highest nearest the wall at the
  // start, which the flow carries (tank/run.hpp pressure_reference); "fixed_point": at the
  // particle nearest that particle's start, re-chosen before every step; "consistent": at the
  // carried particle, with the PPE's source made consistent so that nothing leaves through it
  // (flow/projection.hpp FlowParams::consistent_source; docs/tank.md, session 14).
  std::string pressure_anchor = "particle";
  // What the run computes (solver.mode): "moving" turns the impeller through the liquid in time
  // (tank/run.hpp); "quasi_static" freezes it at a few angles over one symmetry period and
  // marches the incremental projection in pseudo-time to the steady Stokes flow there
  // (tank/quasi_static.hpp: the creeping-flow limit, Re -> 0, of Np Re).
  std::string mode = "moving";
  // [quasi_static]
  int qs_angles = 3;           // impeller angles over one period 2 pi / lcm(blades, baffles)
  int qs_first_angle = 0;      // the run does angles k = first_angle .. angles - 1 of that grid (one
                               // angle of a size too big for the whole period in one sitting)
  double qs_dt = 1.6;          // the pseudo-time step, in l0^2 / nu
  int qs_max_steps = 200;      // pseudo-time steps at most per angle
  int qs_min_steps = 40;       // and at least
  double qs_tolerance = 2e-3;  // steady: the drive torque changed less than this fraction over the last 10 steps
                               // and the residual is below qs_residual_tolerance (tank/stop_rule.hpp)
  // The fill's lattice offset in x and y, in l0 (tank/geometry.hpp fill_liquid): 0 puts the four
  // baffles' mid-planes on lattice planes; 0.5 (the moving run's) left a 1.33 l0 void beside
  // every baffle at 3e4, where a mode grew 15 % a step (docs/tank.md, session 9).
  double qs_lattice_offset = 0.0;
  // The accelerated fixed point (session 10; flow/anderson.hpp): "anderson" solves the frozen
  // march's fixed point by Anderson acceleration of depth anderson_depth and stops when the
  // step's weighted change |step(s) - s| fell below residual_tolerance of the first step's;
  // "none" (the default) is the plain march, which needs the torque rule above and the same
  // residual bound (session 11: the torque alone fired with the residual 7e-2). The fixed point is
  // ill-conditioned (near-null pressure modes by the walls; docs/tank.md, session 10), so the
  // accelerated march does not give a better Np Re.
  std::string qs_acceleration = "none";
  int qs_anderson_depth = 20;
  double qs_residual_tolerance = 1e-6;
  // Session 10 (tank/fill.hpp): "conforming" places each lattice column's particles evenly
  // between the horizontal faces over it and moves those near a vertical face out to l0/2
  // (first row 0.5-0.9 l0 from every face); "lattice" keeps fill_liquid's (a 1-1.5 l0 void over
  // faces just below a lattice plane: the disk's upper face at 3e4). fill_min_spacing (in l0):
  // a moved particle closer than this to another is removed.
  std::string qs_fill = "conforming";
  double qs_fill_min_spacing = 0.6;
  // Session 10 (flow/projection.hpp FlowParams::pressure_keep, theta): the frozen march's
  // incremental step keeps theta p^n; 1 is the step as before. theta < 1 scales the slow
  // pressure modes' growth by about theta (the 2D box probe, docs/tank.md).
  double qs_pressure_keep = 1.0;
  // Session 11 (FlowParams::consistent_increment): "neumann" (the default, the step as before)
  // gives the increment plain dp/dn = 0 mirrors; "consistent" gives them (1 - theta) of p^n's
  // wall closure, so theta < 1 leaves no Neumann layer at the walls (docs/tank.md, session 11).
  std::string qs_increment_wall = "neumann";
  // Session 11 (FlowParams::pressure_stabilisation, epsilon in l0^2 / mu): the PPE's source
  // takes div u* - epsilon l0^2/mu (L p^n), a stabilisation whose fixed point does not depend
  // on the pseudo time step or theta; 0 (the default): none. stabilisation_rows = "interior"
  // leaves it out of the rows that see a wall mirror.
  double qs_stabilisation = 0.0;
  std::string qs_stabilisation_rows = "all";
  std::string qs_stabilisation_form = "laplacian";  // "difference": epsilon (L - D G) p^n
  // Session 13 (FlowParams::pressure_keep_rows, flow/keep_rows.hpp): where pressure_keep applies:
  // "all" rows (the default), or only the rows within pressure_keep_distance l0 (0: every row that
  // sees one of their mirrors) of the impeller ("moving_walls") or of any wall ("walls"), theta = 1
  // elsewhere. modes: Arnoldi steps on the frozen step's linear part after each angle's march
  // (tank/frozen_modes.hpp: where the slowest modes sit; 0: none).
  std::string qs_pressure_keep_rows = "all";
  double qs_pressure_keep_distance = 0.0;
  int qs_modes = 0;
  // Session 15 (FlowParams::consistent_source in the frozen march): "particle" (the default, the
  // step as before) pins the pressure at the bulk particle and lets the all-Neumann PPE's
  // inconsistent part leave through it; "consistent" shifts the source so nothing does (a second
  // pressure solve a step), which removes the near-uniform pressure modes that grow at theta = 1.
  std::string qs_pressure_anchor = "particle";
  // Session 16 (FlowParams::pressure_force in the frozen step): "lsmps" (the default, the step as
  // before) or "conservative" (the central antisymmetric pair form of the pressure gradient, whose
  // liquid pairs add no force and no torque: flow/conservative_gradient.hpp).
  std::string qs_pressure_force = "lsmps";
  // [output]
  int vtu_per_revolution = 4;  // VTU frames per revolution, 0 = none

  // Derived quantities (SI).
  double T() const { return tank_diameter; }
  // The nominal impeller diameter D: the disk, blades, hub and shaft are sized in units of it.
  double D() const { return impeller_diameter * tank_diameter; }
  // The diameter the blade tips sweep: blades are centred on the disk's rim (the standard
  // mounting), so the tips are at 3D/8 + D/8 = D/2 for the standard proportions. This is the D
  // of Re and Np.
  double swept_diameter() const { return (disk_diameter + blade_length) * D(); }
  double H() const { return liquid_height * tank_diameter; }
  double kinematic_viscosity() const { return speed * swept_diameter() * swept_diameter() / reynolds; }
  double omega() const;  // 2 pi N (rad/s)
  // Spacing l0 from the particle count and the tank's volume.
  double spacing() const;
  bool quasi_static() const { return mode == "quasi_static"; }
  // The impeller angle after which blades and baffles repeat: 2 pi / lcm(blades, baffles).
  double symmetry_period() const;

  // Throws pamg::Error naming the first key out of range ("tank: geometry.blade_length = ...").
  void validate() const;
};

// The scene file over the defaults. Throws pamg::Error for syntax errors, wrong types, unknown
// keys and out-of-range values (the last through validate()).
Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& text, const std::string& source_name);

}  // namespace pamg::mps::tank
