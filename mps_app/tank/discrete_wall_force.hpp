#pragma once
// The impeller's torque from the wall as the discretised momentum equation sees it (issue 10
// item 3; flow/wall_force.hpp): the moments about the axis of the terms the impeller's mirrors
// put into the liquid particles' pressure gradient (the pressure part) and viscous Laplacian (the
// viscous part), on the step's own stencil, closure and guard. The route (np_re_wall_force) takes
// the pressure part in the symmetric form (the difference form, the step's as written, leaves the
// walls almost no pressure: kept under wall_force_difference) and the Laplacian's viscous part,
// moments at the particles. The drive torque is the moment of the impeller's terms on the liquid;
// the tank's is minus that of its walls and baffles. With the liquid's own terms' moments (pairs
// and self terms: not zero, the LSMPS operators are not antisymmetric) they balance at a converged
// frozen state; `residue` says how far the field is from it (docs/history/tank-log.md, session 15).
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "flow/projection.hpp"
#include "tank/run.hpp"
#include "tank/scene.hpp"

namespace pamg::mps::tank {

struct WallForceTorque {
  double drive = 0.0, drive_pressure = 0.0, drive_viscous = 0.0;  // the impeller's polygons (N m)
  double tank = 0.0, tank_pressure = 0.0, tank_viscous = 0.0;     // the liquid's torque on the tank (body 0)
  double liquid_pressure = 0.0, liquid_viscous = 0.0;             // the liquid-liquid terms' moment
  double gravity = 0.0;                                           // gravity's moment (0 about a vertical axis)
  // drive - tank + liquid + gravity: the moment of the particles' rho V (u^{n+1} - u^n)/dt, 0 at the fixed point.
  double residue = 0.0;
  std::vector<std::pair<std::string, std::pair<double, double>>> parts;  // impeller parts: (pressure, viscous) drive
  // The pressure part in the symmetric form (flow/wall_force.hpp): the impeller's, the tank's,
  // the liquid pairs' and the self terms' moments, the impeller's parts, and the impeller's drive
  // per pascal of a constant pressure level (N m / Pa: zero for an exact closed-body sum).
  double drive_pressure_symmetric = 0.0, tank_pressure_symmetric = 0.0, liquid_symmetric = 0.0, self_symmetric = 0.0;
  std::vector<std::pair<std::string, double>> parts_symmetric;
  double drive_per_pressure_level = 0.0;
  // The viscous part in the impeller's frame (flow/wall_force.hpp, polygon_rigid): the Laplacian
  // form's terms of u minus those of the impeller's rigid rotation, whose stress is zero.
  double drive_viscous_frame = 0.0;
  std::vector<std::pair<std::string, double>> parts_viscous_frame;
  // The same with the mirror terms' moments at the wall (flow/wall_force.hpp, polygon_at_wall):
  // symmetric pressure, viscous, viscous in the frame.
  double drive_pressure_at_wall = 0.0, drive_viscous_at_wall = 0.0, drive_viscous_frame_at_wall = 0.0;
  long long mirrors = 0, guarded = 0;
  bool predicted = false;  // the viscous terms from the step's u* (else from the projected u)
};

// The frozen-rotor run's flow parameters (tank/quasi_static.hpp): flow_params with the scene's
// quasi_static keys, no shifting, no density term, the pseudo-time step qs_dt l0^2 / nu.
flow::FlowParams<3> frozen_flow_params(const Scene& s, const TankState& state);

// On the state's layout, velocity (u^n) and pressure; predicted: the last step's u* (empty: the
// state's velocity), fp: the step's parameters; conservative_pairs: the step's conservative
// pressure weights on this layout (flow::FlowSolver::conservative_weights().pair; empty: made
// again, as flow::wall_force_split does).
WallForceTorque wall_force_torque(const TankState& state, const flow::FlowParams<3>& fp,
                                  std::span<const pp::Vec<3>> predicted,
                                  std::span<const pp::Vec<3>> conservative_pairs = {});

// The mean over the angles of a frozen-rotor run (parts by name, as the first's).
WallForceTorque mean_wall_force(const std::vector<WallForceTorque>& per_angle);

// The keys of summary.json and torque_balance.json: np_re_wall_force, torque_wall_force(_pressure,
// _viscous), tank_wall_force(_pressure, _viscous), wall_force_liquid_moment, wall_force_residue,
// wall_force_parts, wall_force_velocity, wall_force_guarded_rows.
void add_wall_force_keys(nlohmann::ordered_json& j, const Scene& s, const WallForceTorque& t);

}  // namespace pamg::mps::tank
