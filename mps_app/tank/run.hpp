#pragma once
// The stirred-tank run: the scene's geometry and liquid, the impeller's torque and power number
// as the run measures them, and the outputs (torque.csv, summary.json, VTU frames).
//
// The flow is issue 9's incompressible LSMPS step (mps_app/flow/FlowSolver: implicit viscosity
// and pressure projection through pamg::Backend, no-slip mirror walls with the impeller's
// velocity); this file sets it up for the tank and drives it (tank/driver.hpp).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "flow/projection.hpp"
#include "tank/fill.hpp"
#include "tank/geometry.hpp"
#include "tank/scene.hpp"
#include "tank/torque.hpp"

namespace pamg::mps::tank {

// The liquid and the walls at t = 0, ready for a flow step. Built in place (the geometry must
// not move once mirror walls point at it).
struct TankState {
  TankGeometry geometry;
  double spacing = 0.0;               // l0
  double dt = 0.0;                    // courant l0 / (pi N D)
  int steps_per_revolution = 0;
  std::vector<pp::Vec<3>> position;   // liquid particles
  std::vector<pp::Vec<3>> velocity;
  std::vector<double> pressure;
  TankState() = default;
  TankState(const TankState&) = delete;
  TankState& operator=(const TankState&) = delete;
};

// Geometry + liquid at rest (the lattice kept half a spacing from the walls), the impeller
// turned by `angle` (rad) before the fill (the frozen-rotor evaluation's angles).
// lattice_offset: fill_liquid's (the moving run keeps 0.5).
void prepare(const Scene& s, TankState& state, double angle = 0.0, double lattice_offset = 0.5);
// The same with the fill's rule (tank/fill.hpp: the quasi-static run's quasi_static_fill(s)).
void prepare(const Scene& s, TankState& state, double angle, const FillRule& fill);

// The flow solver's parameters of the moving run (the quasi-static one changes a few).
flow::FlowParams<3> flow_params(const Scene& s, const TankState& state);
// A closed tank fixes the pressure's constant at one particle: the highest, nearest the wall
// (the flow solver's pressure outlet, one particle set).
std::vector<std::uint8_t> pressure_reference(const std::vector<pp::Vec<3>>& x);
// The flag of the particle nearest `point` (solver.pressure_anchor = "fixed_point"; the first of
// equals).
std::vector<std::uint8_t> nearest_particle(const std::vector<pp::Vec<3>>& x, const pp::Vec<3>& point);

// The torque on the impeller (every polygon of its body: disk, hub, shaft, blades) from the
// state's field: the liquid's torque on it about +z, and the drive torque = minus that (what
// the motor supplies: positive when the liquid resists the rotation).
struct ImpellerTorque {
  Torque liquid_on_impeller;
  double drive = 0.0, drive_pressure = 0.0, drive_viscous = 0.0;
  double power = 0.0;         // 2 pi N drive
  double power_number = 0.0;  // P / (rho N^3 D^5), D the swept diameter
};
ImpellerTorque impeller_torque(const Scene& s, const TankState& state);

// The wall-stress fit settings every torque of the tank uses (fits of the operators' radius,
// the liquid's density and viscosity, about +z); wetted: the points inside the liquid.
TorqueOptions torque_options(const Scene& s, const TankState& state);

class TankCheckpoints;  // tank/checkpoint.hpp

// The drive torque through the liquid after one step of the moving run (N m): through each
// control cylinder, the stress route plus the convective flux (tank/moving_control.hpp).
struct ControlReading {
  std::array<double, 2> control{};
};

struct RunOptions {
  std::string out = "tank_out";
  bool progress = true;
  bool plot = true;  // draw the charts with scripts/plot_tank.py at the end
  // Checkpoints, signal stops and resume (tank/checkpoint.hpp); none when null.
  TankCheckpoints* checkpoints = nullptr;
  // The quasi-static run (no checkpoints): SIGINT / SIGTERM end it after the current step with
  // its summary (tank/quasi_static.hpp); off, the signals act as usual.
  bool stop_on_signals = false;
  // Steps (1-based) whose linear systems (three viscous components and the pressure) are
  // written as Matrix Market under out/systems/ (step_N_<system>.mtx and step_N_<system>_rhs.mtx),
  // to be solved again with other solvers (scripts/tank_compare_solvers.py).
  std::vector<long> dump_steps{};
  // Called by drive() after step n's torque, with the state at t + dt (the impeller turned):
  // the moving run writes moving.csv from it (tank/moving_control.hpp). None when empty.
  std::function<void(long n, const TankState& state)> after_step{};
  // The moving run's routes through the liquid (session 14), called by drive() after step n's
  // torque (before after_step) with the same state. When set, the stop rule and summary.json's
  // np_re / power_number / torque take the cylinders' mean (tank/driver.hpp); empty: the
  // impeller's wall fits, as before (the driver's tests with a still liquid).
  std::function<ControlReading(long n, const TankState& state)> control{};
};

// Writes tank.obj and tank_walls.vtu under out, runs the flow until the torque is steady or the
// scene's revolutions are done (tank/driver.hpp: torque.csv, summary.json, liquid_*.vtu,
// liquid_final.csv), then draws the charts.
void run(const Scene& s, const RunOptions& o);

}  // namespace pamg::mps::tank
