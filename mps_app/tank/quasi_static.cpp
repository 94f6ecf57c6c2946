#include "tank/quasi_static.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "common/resources.hpp"
#include "common/run_script.hpp"
#include "flow/anderson.hpp"
#include "flow/frozen.hpp"
#include "flow/memory.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/output.hpp"
#include "tank/balance.hpp"
#include "tank/control_torque.hpp"
#include "tank/stop_rule.hpp"

namespace pamg::mps::tank {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

pp::ParticleSet<3> particle_set(const TankState& st) {
  pp::ParticleSet<3> set;
  set.reserve(st.position.size());
  for (std::size_t i = 0; i < st.position.size(); ++i)
    set.add(st.position[i], pp::Kind::fluid, st.velocity[i], st.pressure[i]);
  return set;
}

struct AngleResult {
  double angle = 0.0;
  long particles = 0;
  int steps = 0;
  bool steady = false;
  ImpellerTorque impeller;
  Torque tank;
  std::vector<ControlTorque> control;
  double seconds = 0.0;
  double residual = 0.0;  // weighted |step(s) - s| of the last step over the first step's
  double torque_change = 0.0;  // the drive torque's change over the last 10 steps (a fraction)
  std::string stop_reason;     // tank/stop_rule.hpp
  long restarts = 0, dropped = 0;  // Anderson's (flow/anderson.hpp)
};


// The closed tank's pressure constant is fixed at one particle. The moving run's (run.cpp: the
// highest, nearest the wall) sits in the corner of wall and lid, where the frozen march grew a
// local mode (docs/tank.md, session 8). Here it is the liquid particle nearest a point in the
// bulk: mid-way between two baffles, r = 0.3 T (between the blade tips and the baffles' edges),
// z = 0.7 H (above the impeller), far from every wall.
std::vector<std::uint8_t> bulk_pressure_reference(const Scene& s, const std::vector<pp::Vec<3>>& x) {
  const double a = std::numbers::pi / std::max(1, s.baffles), r = 0.3 * s.T();
  const pp::Vec<3> target(r * std::cos(a), r * std::sin(a), 0.7 * s.H());
  std::vector<std::uint8_t> reference(x.size(), 0);
  std::size_t best = 0;
  for (std::size_t i = 1; i < x.size(); ++i)
    if ((x[i] - target).squaredNorm() < (x[best] - target).squaredNorm()) best = i;
  if (!x.empty()) reference[best] = 1;
  return reference;
}
}  // namespace

void run_quasi_static(const Scene& s, const RunOptions& o) {
  std::filesystem::create_directories(o.out);
  std::ofstream csv(o.out + "/torque.csv"), steps_csv(o.out + "/quasi_static.csv");
  if (!csv || !steps_csv) throw Error("tank: cannot write under '" + o.out + "'");
  csv.precision(10);
  steps_csv.precision(10);
  csv << "t,revolutions,torque,pressure,viscous,Np\n";
  steps_csv << "angle_deg,step,torque,pressure,viscous,tank_torque,control_torque_1,control_torque_2,max_change,growth,turn,residual,dp_max\n";
  const double period = s.symmetry_period(), omega = s.omega();
  const auto t_run = Clock::now();
  double pressure_seconds = 0.0, viscous_seconds = 0.0, step_seconds = 0.0;
  long pressure_iterations = 0, viscous_iterations = 0, total_steps = 0, guarded = 0;
  std::vector<AngleResult> results;
  std::size_t polygons = 0;
  double spacing = 0.0, dt = 0.0;
  for (int k = 0; k < s.qs_angles; ++k) {
    const auto t_angle = Clock::now();
    AngleResult a;
    a.angle = period * k / s.qs_angles;
    TankState st;
    prepare(s, st, a.angle, quasi_static_fill(s));
    if (k == 0) {
      write_obj(o.out + "/tank.obj", st.geometry.walls);
      pp::write_walls_vtu<3>(o.out + "/tank_walls.vtu", st.geometry.walls);
      const auto memory =
          flow::estimate_flow_memory(3, static_cast<long long>(st.position.size()), s.radius, s.pressure_solver, 1);
      if (memory.known) {
        if (o.progress) std::fprintf(stderr, "tank: expected peak memory %.3f GB (%s)\n", memory.bytes / 1e9, memory.detail.c_str());
        require_memory(memory.bytes, "the tank with " + std::to_string(st.position.size()) + " particles (" + memory.detail + ")");
      }
    }
    flow::FlowParams<3> fp = flow_params(s, st);
    // Fixed particles: nothing to shift, no density error to restore (a constant source would
    // pile up in the incremental pressure); the pseudo-time step in l0^2/nu.
    fp.incremental = true;
    fp.pressure_keep = s.qs_pressure_keep;
    fp.consistent_increment = s.qs_increment_wall == "consistent";
    fp.pressure_stabilisation = s.qs_stabilisation;
    fp.stabilisation_interior = s.qs_stabilisation_rows == "interior";
    fp.stabilisation_difference = s.qs_stabilisation_form == "difference";
    fp.shifting = 0.0;
    fp.density_relaxation = 0.0;
    fp.dt = s.qs_dt * st.spacing * st.spacing / fp.nu;
    polygons = st.geometry.walls.size();
    spacing = st.spacing;
    dt = fp.dt;
    const std::vector<pp::Vec<3>> layout = st.position;
    flow::FlowSolver<3> solver(st.geometry.walls, fp, st.position, st.velocity);
    solver.set_pressure_outlet(bulk_pressure_reference(s, st.position));
    solver.walls_moved();
    a.particles = static_cast<long>(layout.size());
    if (o.progress)
      std::fprintf(stderr, "tank quasi-static: angle %.2f deg (%d of %d over %.1f deg), %zu liquid particles "
                   "(l0 %.4g m), pseudo dt %.4g s = %.3g l0^2/nu, Re %.3g\n", a.angle * 180 / std::numbers::pi,
                   k + 1, s.qs_angles, period * 180 / std::numbers::pi, layout.size(), st.spacing, fp.dt, s.qs_dt,
                   s.reynolds);
    std::vector<double> drive;
    // The march's change a step, delta_n = s_{n+1} - s_n, follows delta_{n+1} = J delta_n (the step
    // is affine on a frozen layout): the ratio of its norms is the dominant growth factor and its
    // turn (the cosine between successive changes) says whether that mode alternates (-1) or
    // creeps (+1).
    std::vector<pp::Vec<3>> du_prev;
    std::vector<double> dp_prev;
    double growth = 0.0, turn = 0.0;
    const double tip_speed = std::numbers::pi * s.speed * s.swept_diameter();
    // The fixed-point solve (Scene::qs_acceleration). Its norm weighs a velocity by the tip speed
    // and a pressure by the viscous stress mu U / l0 of the tip speed over one spacing, so that
    // neither part swamps the least squares (the blades' pressures are ~1e4 Pa).
    const bool accelerate = s.qs_acceleration == "anderson";
    const double mu = s.density * s.kinematic_viscosity();
    std::vector<double> weight(4 * layout.size(), 1.0 / tip_speed);
    for (std::size_t i = 0; i < layout.size(); ++i) weight[4 * i + 3] = st.spacing / (mu * tip_speed);
    flow::AndersonParams ap;
    ap.depth = s.qs_anderson_depth;
    flow::Anderson anderson(weight.size(), ap, weight);
    double residual0 = 0.0;
    for (int n = 1; n <= s.qs_max_steps; ++n) {
      const std::vector<pp::Vec<3>> u_before = solver.velocities();
      const std::vector<double> p_before = solver.pressures();
      const std::vector<double> x_before = accelerate ? flow::frozen_state<3>(solver) : std::vector<double>{};
      const auto fi = flow::frozen_step<3>(solver, layout);
      double residual = 0.0, dp_max = 0.0;  // weighted |step(s) - s|; its largest |dp| (Pa)
      {
        std::vector<pp::Vec<3>> du(u_before.size());
        std::vector<double> dp(p_before.size());
        double nn = 0.0, np = 0.0, dot = 0.0;
        for (std::size_t i = 0; i < du.size(); ++i) {
          du[i] = solver.velocities()[i] - u_before[i];
          dp[i] = solver.pressures()[i] - p_before[i];
          nn += du[i].squaredNorm();
          if (!du_prev.empty()) np += du_prev[i].squaredNorm(), dot += du[i].dot(du_prev[i]);
        }
        for (std::size_t i = 0; i < du.size(); ++i) {
          const double w = weight[4 * i + 3] * dp[i];
          residual += du[i].squaredNorm() / (tip_speed * tip_speed) + w * w;
          dp_max = std::max(dp_max, std::abs(dp[i]));
        }
        residual = std::sqrt(residual);
        if (n == 1) residual0 = residual > 0.0 ? residual : 1.0;
        residual /= residual0;
        growth = np > 0.0 ? std::sqrt(nn / np) : 0.0;
        turn = np > 0.0 && nn > 0.0 ? dot / std::sqrt(nn * np) : 0.0;
        du_prev = std::move(du);
        dp_prev = std::move(dp);
      }
      a.steps = n;
      ++total_steps;
      step_seconds += fi.step.seconds;
      pressure_seconds += fi.step.ppe_seconds;
      viscous_seconds += fi.step.viscous_seconds;
      pressure_iterations += fi.step.ppe_iterations;
      viscous_iterations += fi.step.viscous_iterations;
      guarded += fi.step.guarded;
      st.position = layout;
      st.velocity = solver.velocities();
      st.pressure = solver.pressures();
      a.control.clear();
      for (double R : control_radii(s)) a.control.push_back(control_torque(s, st, R));
      drive.push_back(0.5 * (a.control[0].drive + a.control[1].drive));
      // Steady (tank/stop_rule.hpp): the control cylinders' torque moved less than the tolerance
      // over the last 10 steps and the residual is small (the wall fits on the plates are not the
      // monitor: under this scheme their pressure drifts, docs/tank.md).
      const double change = n > 10 ? std::abs(drive.back() - drive[drive.size() - 11]) / std::abs(drive.back())
                                   : std::numeric_limits<double>::infinity();
      const StopDecision stop = quasi_static_stop(s, n, change, residual);
      const bool converged = stop.converged, last = stop.last;
      a.residual = residual;
      a.torque_change = change;
      a.stop_reason = stop.reason;
      // The wall fits (half a step's time at 8.5e3) only every 10 steps and at the last: they are
      // reported, not the monitor; the CSV repeats the last value between.
      if (n == 1 || n % 10 == 0 || last) {
        a.impeller = impeller_torque(s, st);
        if (!std::isfinite(a.impeller.drive))
          throw Error("tank quasi-static: the torque is not finite at angle " + std::to_string(k) + ", step " +
                      std::to_string(n));
        a.tank = tank_torque(s, st);
      }
      steps_csv << a.angle * 180 / std::numbers::pi << ',' << n << ',' << a.impeller.drive << ','
                << a.impeller.drive_pressure << ',' << a.impeller.drive_viscous << ',' << a.tank.total << ','
                << a.control[0].drive << ',' << a.control[1].drive << ',' << fi.max_change / tip_speed << ',' << growth
                << ',' << turn << ',' << residual << ',' << dp_max << '\n';
      steps_csv.flush();
      if (o.progress && (n % 10 == 0 || n == 1))
        std::fprintf(stderr, "tank quasi-static: step %d  drive torque %.5g N m (pressure %.3g, viscous %.3g)  "
                     "tank %.5g N m  control %.5g / %.5g N m  change/10 steps %.2e  max |du| %.2e tip speed  "
                     "at r %.3g z %.3g theta %.0f deg, p there %.3g Pa  growth %.4f turn %+.3f  residual %.3e  step %.3g s\n", n, a.impeller.drive,
                     a.impeller.drive_pressure, a.impeller.drive_viscous, a.tank.total, a.control[0].drive,
                     a.control[1].drive, change, fi.max_change / tip_speed, layout[fi.max_at].head<2>().norm(),
                     layout[fi.max_at][2], std::atan2(layout[fi.max_at][1], layout[fi.max_at][0]) * 180 / std::numbers::pi,
                     st.pressure[fi.max_at], growth, turn, residual, fi.step.seconds);
      if (converged) {
        a.steady = true;
        break;
      }
      if (accelerate && n < s.qs_max_steps) {
        // The next state from this step's (x, step(x)); the last step's output stays the result.
        flow::set_frozen_state<3>(solver, layout, anderson.next(x_before, flow::frozen_state<3>(solver)));
        a.restarts = anderson.restarts();
        a.dropped = anderson.dropped();
      }
    }
    a.seconds = since(t_angle);
    const double t = a.angle / omega;
    csv << t << ',' << t * s.speed << ',' << a.impeller.drive << ',' << a.impeller.drive_pressure << ','
        << a.impeller.drive_viscous << ',' << a.impeller.power_number << '\n';
    csv.flush();
    char name[64];
    std::snprintf(name, sizeof name, "/liquid_angle_%02d.vtu", k);
    pp::write_vtu<3>(o.out + name, particle_set(st));
    if (k + 1 == s.qs_angles) {
      pp::write_csv<3>(o.out + "/liquid_final.csv", particle_set(st));
      // The predicted u* (no-slip through the mirrors; the projected u slips by (1 - theta) dt/rho
      // grad phi when theta < 1): `--torque-balance` on it tells the wall fits' reading apart.
      const std::vector<pp::Vec<3>> projected = st.velocity;
      st.velocity = solver.predicted();
      pp::write_csv<3>(o.out + "/liquid_final_predicted.csv", particle_set(st));
      st.velocity = projected;
    }
    {
      // The last step's change per particle: where a mode that still grows sits.
      std::snprintf(name, sizeof name, "/change_angle_%02d.csv", k);
      std::ofstream ch(o.out + name);
      ch.precision(8);
      ch << "x,y,z,du_x,du_y,du_z,dp\n";
      for (std::size_t i = 0; i < du_prev.size(); ++i)
        ch << layout[i][0] << ',' << layout[i][1] << ',' << layout[i][2] << ',' << du_prev[i][0] << ','
           << du_prev[i][1] << ',' << du_prev[i][2] << ',' << dp_prev[i] << '\n';
    }
    if (o.progress)
      std::fprintf(stderr, "tank quasi-static: angle %.2f deg %s after %d steps (%.1f s): drive torque %.5g N m "
                   "(pressure %.3g), Np %.4g; tank %.5g N m (%.3f of it); through r = %.3g m: %.5g N m, r = %.3g m: "
                   "%.5g N m; %s\n", a.angle * 180 / std::numbers::pi, a.steady ? "steady" : "NOT steady", a.steps,
                   a.seconds, a.impeller.drive, a.impeller.drive_pressure, a.impeller.power_number, a.tank.total,
                   a.tank.total / a.impeller.drive, a.control[0].radius, a.control[0].drive, a.control[1].radius,
                   a.control[1].drive, a.stop_reason.c_str());
    results.push_back(std::move(a));
  }
  // Means over the angles.
  const double na = static_cast<double>(results.size());
  double drive = 0, dp = 0, dv = 0, tank = 0, c0 = 0, c1 = 0;
  bool steady = true;
  nlohmann::ordered_json per_angle = nlohmann::json::array();
  for (const auto& a : results) {
    drive += a.impeller.drive / na, dp += a.impeller.drive_pressure / na, dv += a.impeller.drive_viscous / na;
    tank += a.tank.total / na, c0 += a.control[0].drive / na, c1 += a.control[1].drive / na;
    steady = steady && a.steady;
    per_angle.push_back({{"angle_deg", a.angle * 180 / std::numbers::pi}, {"steps", a.steps}, {"steady", a.steady},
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
                         {"anderson_dropped", a.dropped}, {"seconds", a.seconds}});
  }
  const double control = 0.5 * (c0 + c1);
  // The run's: the first angle that did not converge, else the last angle's.
  std::string stop_reason = results.back().stop_reason;
  for (auto it = results.rbegin(); it != results.rend(); ++it)
    if (!it->steady) {
      char at[64];
      std::snprintf(at, sizeof at, "angle %.2f deg: ", it->angle * 180 / std::numbers::pi);
      stop_reason = at + it->stop_reason;
    }
  const double np_of = power_number(power(s.speed, 1.0), s.density, s.speed, s.swept_diameter());  // Np per N m
  const double steps = static_cast<double>(std::max(1L, total_steps)), share = step_seconds > 0 ? step_seconds : 1.0;
  nlohmann::ordered_json j = {
      {"particles", results.front().particles},
      {"polygons", polygons},
      {"reynolds", s.reynolds},
      // The control cylinders' torque (the route that reads no value on the thin plates, and the
      // one the broadside disk verifies: docs/tank.md); the impeller's wall fits beside it.
      {"power_number", control * np_of},
      {"np_re", control * np_of * s.reynolds},
      {"revolutions", results.back().angle / (2.0 * std::numbers::pi)},
      {"seconds", since(t_run)},
      {"seconds_per_step", step_seconds / steps},
      {"steady", steady},
      {"steps", total_steps},
      {"torque", control},
      {"pressure_iterations", static_cast<double>(pressure_iterations) / steps},
      {"pressure_share", pressure_seconds / share},
      {"viscous_iterations", static_cast<double>(viscous_iterations) / steps},
      {"viscous_share", viscous_seconds / share},
      {"spacing", spacing},
      {"dt", dt},
      {"threads", omp_get_max_threads()},
      {"mode", "quasi_static"},
      {"acceleration", s.qs_acceleration},
      {"pressure_keep", s.qs_pressure_keep},
      {"increment_wall", s.qs_increment_wall},
      {"stabilisation", s.qs_stabilisation},
      {"stabilisation_rows", s.qs_stabilisation_rows},
      {"stabilisation_form", s.qs_stabilisation_form},
      {"tolerance", s.qs_tolerance},
      {"residual_tolerance", s.qs_residual_tolerance},
      // Why each angle stopped (tank/stop_rule.hpp); the per-angle reasons are under "angles".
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
      {"guarded_rows", guarded},
      {"angles", per_angle}};
  std::ofstream(o.out + "/summary.json") << j.dump(2) << "\n";
  if (o.progress)
    std::fprintf(stderr, "tank quasi-static: %s, %zu angles, %ld steps (%.1f s): Np Re %.4g / %.4g through the "
                 "control cylinders (Kp ~ 70); %.4g from the impeller's wall stresses (pressure part %.3g), %.4g from "
                 "the tank's\n", steady ? "steady" : "NOT steady", results.size(), total_steps, since(t_run),
                 c0 * np_of * s.reynolds, c1 * np_of * s.reynolds, drive * np_of * s.reynolds, dp / drive,
                 tank * np_of * s.reynolds);
  if (o.plot) run_plot_script("plot_tank.py", o.out);
}

}  // namespace pamg::mps::tank
