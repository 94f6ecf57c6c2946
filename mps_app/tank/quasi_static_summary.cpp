#include "tank/quasi_static_summary.hpp"

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "common/resources.hpp"
#include "common/stop_signals.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::tank {

namespace {
double degrees(double rad) { return rad * 180 / std::numbers::pi; }

nlohmann::ordered_json angle_json(const Scene& s, const AngleResult& a) {
  nlohmann::ordered_json j = {{"angle_deg", degrees(a.angle)}, {"particles", a.particles}, {"steps", a.steps}, {"steady", a.steady},
          {"torque", a.impeller.drive}, {"torque_pressure", a.impeller.drive_pressure},
          {"torque_viscous", a.impeller.drive_viscous}, {"power_number", a.impeller.power_number},
          {"tank_torque", a.tank.total}, {"tank_torque_pressure", a.tank.pressure},
          {"control_radius", {a.control[0].radius, a.control[1].radius}},
          {"control_torque", {a.control[0].drive, a.control[1].drive}},
          {"control_through", {a.control[0].through, a.control[1].through}},
          {"control_walls", {a.control[0].walls, a.control[1].walls}},
          {"residual", a.residual},
          {"torque_change", std::isfinite(a.torque_change) ? nlohmann::json(a.torque_change) : nlohmann::json()},
          {"stop_reason", a.stop_reason}, {"anderson_restarts", a.restarts},
          {"anderson_dropped", a.dropped}, {"seconds", a.seconds}};
  add_wall_force_keys(j, s, a.wall_force);
  return j;
}
}  // namespace

void write_quasi_static_summary(const Scene& s, const RunOptions& o, const std::vector<AngleResult>& results,
                                const QuasiStaticTotals& t) {
  if (results.empty()) throw Error("tank quasi-static: no angle to summarise");
  // Means over the angles done (an interrupted run: those begun, the last one unfinished).
  const double na = static_cast<double>(results.size());
  double drive = 0, dp = 0, dv = 0, tank = 0, c0 = 0, c1 = 0;
  bool steady = true;
  nlohmann::ordered_json per_angle = nlohmann::json::array();
  for (const auto& a : results) {
    drive += a.impeller.drive / na, dp += a.impeller.drive_pressure / na, dv += a.impeller.drive_viscous / na;
    tank += a.tank.total / na, c0 += a.control[0].drive / na, c1 += a.control[1].drive / na;
    steady = steady && a.steady;
    per_angle.push_back(angle_json(s, a));
  }
  const double control = 0.5 * (c0 + c1);
  // The run's: a signal's, else the first angle that did not converge, else the last angle's.
  std::string stop_reason = results.back().stop_reason;
  for (auto it = results.rbegin(); it != results.rend(); ++it)
    if (!it->steady) {
      char at[64];
      std::snprintf(at, sizeof at, "angle %.2f deg: ", degrees(it->angle));
      stop_reason = at + it->stop_reason;
    }
  const bool completed = t.signal == 0 && static_cast<int>(results.size()) == s.qs_angles - s.qs_first_angle;
  if (t.signal != 0)
    stop_reason = std::string("interrupted: stopped by ") + StopSignals::name(t.signal) + " after " + t.interrupted_at +
                  "; " + std::to_string(results.size()) + " of " + std::to_string(s.qs_angles - s.qs_first_angle) +
                  " angles begun, the means are over those (the quasi-static run cannot be resumed)";
  const double np_of = power_number(power(s.speed, 1.0), s.density, s.speed, s.swept_diameter());  // Np per N m
  const double steps = static_cast<double>(std::max(1L, t.steps)), share = t.step_seconds > 0 ? t.step_seconds : 1.0;
  nlohmann::ordered_json j = {
      {"particles", results.front().particles},
      {"polygons", t.polygons},
      {"reynolds", s.reynolds},
      // The control cylinders' torque (the route that reads no value on the thin plates, and the
      // one the broadside disk verifies: docs/tank.md); the impeller's wall fits beside it.
      {"power_number", control * np_of},
      {"np_re", control * np_of * s.reynolds},
      {"revolutions", results.back().angle / (2.0 * std::numbers::pi)},
      {"seconds", t.seconds},
      {"seconds_per_step", t.step_seconds / steps},
      {"steady", steady && completed},
      {"steps", t.steps},
      {"torque", control},
      {"pressure_iterations", static_cast<double>(t.pressure_iterations) / steps},
      {"pressure_share", t.pressure_seconds / share},
      {"viscous_iterations", static_cast<double>(t.viscous_iterations) / steps},
      {"viscous_share", t.viscous_seconds / share},
      {"spacing", t.spacing},
      {"dt", t.dt},
      {"threads", omp_get_max_threads()},
      {"mode", "quasi_static"},
      {"acceleration", s.qs_acceleration},
      {"pressure_keep", s.qs_pressure_keep},
      {"increment_wall", s.qs_increment_wall},
      {"stabilisation", s.qs_stabilisation},
      {"stabilisation_rows", s.qs_stabilisation_rows},
      {"stabilisation_form", s.qs_stabilisation_form},
      {"pressure_keep_rows", s.qs_pressure_keep_rows},
      {"pressure_keep_distance", s.qs_pressure_keep_distance},
      {"pressure_anchor", s.qs_pressure_anchor},
      {"pressure_force", s.qs_pressure_force},
      {"tolerance", s.qs_tolerance},
      {"first_angle", s.qs_first_angle},
      {"residual_tolerance", s.qs_residual_tolerance},
      // As the moving run's (tank/checkpoint.cpp): "completed" or the signal's name.
      {"completed", completed},
      {"stop", t.signal != 0 ? StopSignals::name(t.signal) : "completed"},
      // Why it stopped (tank/stop_rule.hpp, or the signal); the per-angle reasons are under "angles".
      {"stop_reason", stop_reason},
      {"np_re_route", "control cylinders (mean of np_re_control)"},
      {"np_re_wall", drive * np_of * s.reynolds},
      {"torque_wall", drive},
      {"torque_pressure", dp},
      {"torque_viscous", dv},
      {"np_re_tank", tank * np_of * s.reynolds},
      {"tank_over_impeller", tank / drive},
      {"tank_over_control", tank / control},
      {"np_re_control", {c0 * np_of * s.reynolds, c1 * np_of * s.reynolds}},
      {"guarded_rows", t.guarded},
      // The printed estimate against the measured peak resident set, and the peak after each
      // stage of the first angle (tank/quasi_static_summary.hpp).
      {"memory_estimate_bytes", t.memory.estimate},
      {"peak_rss_bytes", peak_rss_bytes()},
      {"peak_rss_stages",
       {{"after_fill", t.memory.after_fill}, {"after_solver", t.memory.after_solver},
        {"after_first_step", t.memory.after_first_step}}},
      {"angles", per_angle}};
  {
    std::vector<WallForceTorque> wf;
    for (const auto& a : results) wf.push_back(a.wall_force);
    add_wall_force_keys(j, s, mean_wall_force(wf));  // appended: the keys above keep their order
  }
  std::ofstream(o.out + "/summary.json") << j.dump(2) << "\n";
  if (o.progress)
    std::fprintf(stderr, "tank quasi-static: %s, %zu angles, %ld steps (%.1f s): Np Re %.4g / %.4g through the "
                 "control cylinders (Kp ~ 70); %.4g from the impeller's wall stresses (pressure part %.3g), %.4g from "
                 "the tank's; peak memory %.3f GB (estimate %.3f GB)\n",
                 t.signal ? "INTERRUPTED" : steady ? "steady" : "NOT steady", results.size(), t.steps, t.seconds,
                 c0 * np_of * s.reynolds, c1 * np_of * s.reynolds, drive * np_of * s.reynolds, dp / drive,
                 tank * np_of * s.reynolds, peak_rss_bytes() / 1e9, t.memory.estimate / 1e9);
}

}  // namespace pamg::mps::tank
