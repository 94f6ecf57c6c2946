#pragma once
// The tank's time loop around a flow step: advance the liquid (the flow step's job), turn the
// impeller, measure the torque, write torque.csv as the run goes, report progress on
// stderr, stop when the torque is steady (SteadyTorque) or after the scene's revolutions, and
// write summary.json. The flow step is a function so that the incompressible LSMPS step of
// mps_app/flow/ (issue 9) plugs in when it exists; the loop itself is tested with a step that
// holds the liquid still.
#include <functional>
#include <string>
#include <vector>

#include "tank/run.hpp"

namespace pamg::mps::tank {

// What one flow step did, for the summary's solve shares.
struct StepReport {
  int pressure_iterations = 0;
  double pressure_seconds = 0.0;
  int viscous_iterations = 0;   // summed over the velocity components
  double viscous_seconds = 0.0;
};

// Advances the liquid of `state` by dt with the walls where they are at the step's start; the
// driver turns the impeller after it.
using FlowStep = std::function<StepReport(TankState& state, double dt)>;

struct DriveResult {
  long steps = 0;
  double revolutions = 0.0;
  bool steady = false;
  double torque = 0.0;        // drive torque at the end (N m)
  double power_number = 0.0;  // at the end
  double seconds = 0.0;
};

// Every step's torques by each route (a resumed run gets them back from its checkpoint), for
// summary.json's means over the last revolution. control_1/2 stay empty without
// RunOptions::control.
struct TorqueRecords {
  std::vector<double> revolutions, wall, control_1, control_2;
  // The mean of `v` over the records of the last revolution (rev > last rev - 1; all of them in
  // a run shorter than that); NaN when v is empty.
  double last_revolution_mean(const std::vector<double>& v) const;
  // What the stop rule watches at record k: the cylinders' mean when the run reads them, else
  // the impeller's wall fits (a checkpoint's resume feeds the detector from these).
  double watched(std::size_t k) const {
    return control_1.empty() ? wall[k] : 0.5 * (control_1[k] + control_2[k]);
  }
};

// Columns of torque.csv: t, revolutions, torque, pressure, viscous, Np (drive torque and its
// parts in N m). summary.json: particles, polygons, reynolds, power_number, np_re,
// revolutions, seconds, seconds_per_step, steady, steps, torque, pressure_iterations,
// pressure_share, viscous_iterations, viscous_share (mean iterations per step, share of the
// step's time), spacing, dt, threads, cycle_coefficients, incremental_pressure, pressure_keep,
// pressure_anchor (session 14: solver.pressure_anchor),
// and the routes (session 14, the frozen run's keys): np_re_route, np_re_wall (the impeller's
// wall fits), np_re_wall_last, torque_wall, torque_wall_last (what torque was before), steady_route; with RunOptions::control also
// np_re_control (both cylinders), np_re_tank and torque_tank (the tank's wall fits at the last
// step only: at every step they cost half a step at 8.5e3). With it power_number, np_re and
// torque are the cylinders' (the mean of both, each the mean over the last revolution, as the
// frozen run's) and the stop rule watches the cylinders' mean; without it the impeller's wall
// fits at the last step (np_re_wall_last) and the stop rule watches those (as before).
// liquid_final.csv: the last field (particles' CSV). RunOptions::after_step is
// called after each step's torque (run.cpp: moving.csv).
DriveResult drive(const Scene& s, TankState& state, const FlowStep& step, const RunOptions& o);

}  // namespace pamg::mps::tank
