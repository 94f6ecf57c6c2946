#pragma once
// What the frozen-rotor evaluation (tank/quasi_static.hpp) keeps per angle and for the run, and
// its summary.json: the means over the angles done, the routes, why it stopped (a converged or
// exhausted march, or a stop signal), and the memory it measured against the estimate it printed.
#include <cstdint>
#include <string>
#include <vector>

#include "tank/control_torque.hpp"
#include "tank/discrete_wall_force.hpp"
#include "tank/run.hpp"

namespace pamg::mps::tank {

struct AngleResult {
  double angle = 0.0;
  long particles = 0;
  int steps = 0;
  bool steady = false;
  ImpellerTorque impeller;
  Torque tank;
  std::vector<ControlTorque> control;
  double seconds = 0.0;
  double residual = 0.0;       // weighted |step(s) - s| of the last step over the first step's
  double torque_change = 0.0;  // the drive torque's change over the last 10 steps (a fraction)
  std::string stop_reason;     // tank/stop_rule.hpp, or the signal's
  long restarts = 0, dropped = 0;  // Anderson's (flow/anderson.hpp)
  WallForceTorque wall_force;  // the discrete momentum's wall torque of the last step (tank/discrete_wall_force.hpp)
};

// The peak resident set (getrusage, bytes) after each stage of the first angle: what each
// structure adds is the difference of neighbouring stages (docs/tank.md, "Memory").
struct MemoryStages {
  double estimate = 0.0;              // flow::estimate_flow_memory's, as printed (0: none)
  std::uint64_t after_fill = 0;       // geometry and the liquid's fill
  std::uint64_t after_solver = 0;     // FlowSolver built (neighbour search, mirrors)
  std::uint64_t after_first_step = 0;  // both systems assembled and their hierarchies set up
};

struct QuasiStaticTotals {
  double pressure_seconds = 0.0, viscous_seconds = 0.0, step_seconds = 0.0, seconds = 0.0;
  long pressure_iterations = 0, viscous_iterations = 0, steps = 0, guarded = 0;
  std::size_t polygons = 0;
  double spacing = 0.0, dt = 0.0;
  int signal = 0;              // SIGINT / SIGTERM that stopped the run, 0 if none
  std::string interrupted_at;  // where: "angle 10.00 deg (2 of 3), step 17"
  MemoryStages memory;
};

// Writes o.out/summary.json (and the closing line on stderr when o.progress) from the angles done.
void write_quasi_static_summary(const Scene& s, const RunOptions& o, const std::vector<AngleResult>& results,
                                const QuasiStaticTotals& t);

}  // namespace pamg::mps::tank
