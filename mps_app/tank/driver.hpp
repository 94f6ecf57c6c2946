#pragma once
// The tank's time loop around a flow step: advance the liquid (the flow step's job), turn the
// impeller, measure the torque, write torque.csv as the run goes, report progress on
// stderr, stop when the torque is steady (SteadyTorque) or after the scene's revolutions, and
// write summary.json. The flow step is a function so that the incompressible LSMPS step of
// mps_app/flow/ (issue 9) plugs in when it exists; the loop itself is tested with a step that
// holds the liquid still.
#include <functional>
#include <string>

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

// Columns of torque.csv: t, revolutions, torque, pressure, viscous, Np (drive torque and its
// parts in N m). summary.json: particles, polygons, reynolds, power_number, np_re,
// revolutions, seconds, seconds_per_step, steady, steps, torque, pressure_iterations,
// pressure_share, viscous_iterations, viscous_share (mean iterations per step, share of the
// step's time), spacing, dt, threads, cycle_coefficients, incremental_pressure, pressure_keep.
// liquid_final.csv: the last field (particles' CSV). RunOptions::after_step is
// called after each step's torque (run.cpp: moving.csv).
DriveResult drive(const Scene& s, TankState& state, const FlowStep& step, const RunOptions& o);

}  // namespace pamg::mps::tank
