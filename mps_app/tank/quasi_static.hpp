#pragma once
// The frozen-rotor (quasi-static) evaluation of the tank's power number: `pamg-mps tank
// --quasi-static` or solver.mode = "quasi_static".
//
// In creeping flow the flow is instantaneous: at an impeller angle theta it depends only on the
// geometry at theta and on the walls' velocities there (omega x r on the impeller). So Np Re in
// the Stokes limit (Re -> 0) is the mean over the angles of one symmetry period
// (Scene::symmetry_period) of the torque of the steady Stokes flow with the impeller frozen at
// that angle. At each angle the liquid fills the tank round the frozen impeller, the particles
// stay put (an Eulerian cloud: flow/frozen.hpp), the impeller's mirrors carry omega x r, and the
// incremental projection is marched in pseudo-time (dt = quasi_static.dt l0^2/nu) until the
// control cylinders' torque changed less than quasi_static.tolerance over the last 10 steps and
// the step's residual is below quasi_static.residual_tolerance (tank/stop_rule.hpp), or
// quasi_static.max_steps; summary.json's stop_reason says which. The plain projection is not used here: its fixed point has a
// sqrt(nu dt) pressure layer at the walls that takes half a broadside plate's torque
// (docs/tank.md, session 7).
//
// Three torques each step: on the impeller from the wall fits (torque.csv's columns, with the
// pressure and viscous parts), on the tank from the wall fits (the torque balance), and through
// two cylinders in the liquid between the blade tips and the baffles (tank/control_torque.hpp).
// In a steady Stokes flow all are the same torque. summary.json's np_re is the control
// cylinders': under the incremental scheme the wall fits' pressure on thin plates drifts (the
// broadside disk: wall fit 1.5-2.0 of the exact torque, the sphere through the liquid 0.96-1.00),
// so the wall fits are reported beside it (np_re_wall, np_re_tank), not used.
//
// Outputs under --out: torque.csv (one row per angle: t = theta/omega, revolutions =
// theta/2pi, the impeller's wall-fit torque, its parts, Np), quasi_static.csv (every
// pseudo-step of every angle, all routes, the step's PPE iterations and its viscous ones summed
// over the three components), summary.json (the moving run's keys, revolutions =
// the last angle's, plus mode, the routes, per angle), liquid_final.csv (the last angle) and
// liquid_angle_K.vtu (the field at each angle), charts.
#include "tank/run.hpp"

namespace pamg::mps::tank {

// Returns 0, or the signal (SIGINT, SIGTERM) that stopped it when o.stop_on_signals: the step
// under way ends, summary.json is written over the angles begun (completed false, stop the
// signal's name, stop_reason "interrupted: ..."), no charts.
int run_quasi_static(const Scene& s, const RunOptions& o);

}  // namespace pamg::mps::tank
