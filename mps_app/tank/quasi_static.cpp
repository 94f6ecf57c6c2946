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
#include <optional>

#include "common/resources.hpp"
#include "common/run_script.hpp"
#include "common/stop_signals.hpp"
#include "flow/anderson.hpp"
#include "flow/frozen.hpp"
#include "flow/memory.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/output.hpp"
#include "tank/balance.hpp"
#include "tank/control_torque.hpp"
#include "tank/discrete_wall_force.hpp"
#include "tank/quasi_static_modes.hpp"
#include "tank/quasi_static_summary.hpp"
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

// The closed tank's pressure constant is fixed at one particle. The moving run's (run.cpp: the
// highest, nearest the wall) sits in the corner of wall and lid, where the frozen march grew a
// local mode (docs/tank.md, session 8). Here it is the liquid particle nearest a point in the
// bulk: mid-way between two baffles, r = 0.3 T (between the blade tips and the baffles' edges),
// z = 0.7 H (above the impeller), far from every wall.
std::vector<std::uint8_t> bulk_pressure_reference(const Scene& s, const std::vector<pp::Vec<3>>& x) {
  const double a = std::numbers::pi / std::max(1, s.baffles), r = 0.3 * s.T();
  return nearest_particle(x, pp::Vec<3>(r * std::cos(a), r * std::sin(a), 0.7 * s.H()));
}
}  // namespace

int run_quasi_static(const Scene& s, const RunOptions& o) {
  // SIGINT / SIGTERM: the current step ends, then the summary of what was done (exit 128 + signal).
  std::optional<StopSignals> signals;
  if (o.stop_on_signals) signals.emplace();
  std::filesystem::create_directories(o.out);
  std::ofstream csv(o.out + "/torque.csv"), steps_csv(o.out + "/quasi_static.csv");
  if (!csv || !steps_csv) throw Error("tank: cannot write under '" + o.out + "'");
  csv.precision(10);
  steps_csv.precision(10);
  csv << "t,revolutions,torque,pressure,viscous,Np\n";
  steps_csv << "angle_deg,step,torque,pressure,viscous,tank_torque,control_torque_1,control_torque_2,max_change,growth,turn,residual,dp_max,pressure_iterations,viscous_iterations\n";
  const double period = s.symmetry_period(), omega = s.omega();
  const auto t_run = Clock::now();
  QuasiStaticTotals tot;
  std::vector<AngleResult> results;
  for (int k = s.qs_first_angle; k < s.qs_angles && tot.signal == 0; ++k) {
    if (k > s.qs_first_angle && signals && StopSignals::requested() != 0) {  // came after the last angle's last step
      tot.signal = StopSignals::requested();
      break;
    }
    const auto t_angle = Clock::now();
    AngleResult a;
    a.angle = period * k / s.qs_angles;
    TankState st;
    prepare(s, st, a.angle, quasi_static_fill(s));
    const bool first = k == s.qs_first_angle;
    if (first) tot.memory.after_fill = peak_rss_bytes();
    if (first) {
      write_obj(o.out + "/tank.obj", st.geometry.walls);
      pp::write_walls_vtu<3>(o.out + "/tank_walls.vtu", st.geometry.walls);
      const auto memory =
          flow::estimate_flow_memory(3, static_cast<long long>(st.position.size()), s.radius, s.pressure_solver, 1,
                                     2, s.qs_pressure_force == "conservative");
      if (memory.known) {
        tot.memory.estimate = memory.bytes;
        if (o.progress) std::fprintf(stderr, "tank: expected peak memory %.3f GB (%s)\n", memory.bytes / 1e9, memory.detail.c_str());
        require_memory(memory.bytes, "the tank with " + std::to_string(st.position.size()) + " particles (" + memory.detail + ")");
      }
    }
    const flow::FlowParams<3> fp = frozen_flow_params(s, st);  // tank/discrete_wall_force.hpp
    tot.polygons = st.geometry.walls.size();
    tot.spacing = st.spacing;
    tot.dt = fp.dt;
    const std::vector<pp::Vec<3>> layout = st.position;
    flow::FlowSolver<3> solver(st.geometry.walls, fp, st.position, st.velocity);
    solver.set_pressure_outlet(bulk_pressure_reference(s, st.position));
    solver.walls_moved();
    if (first) tot.memory.after_solver = peak_rss_bytes();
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
      if (first && n == 1) tot.memory.after_first_step = peak_rss_bytes();
      if (n == 1 && o.progress && s.qs_pressure_keep_rows != "all")
        std::fprintf(stderr, "tank quasi-static: pressure_keep %.4g in %lld of %zu rows (%s within %.3g l0), 1 elsewhere\n",
                     s.qs_pressure_keep, fi.step.kept_rows, layout.size(), s.qs_pressure_keep_rows.c_str(),
                     s.qs_pressure_keep_distance);
      if (fi.step.conservative_iterations > 0 && o.progress) {
        const auto& cw = solver.conservative_weights();
        std::fprintf(stderr, "tank quasi-static: conservative pressure weights: %lld pairs, %lld wall terms, %lld one-sided, "
                     "%d CG iterations (%.3g s; %d aggregates, %.3g MB), conditions met to %.1e, correction %.3f of "
                     "the LSMPS weights\n", cw.pairs, cw.wall_terms, cw.one_sided, cw.iterations, cw.seconds,
                     cw.aggregates, cw.coarse_bytes / 1e6, cw.residual, cw.correction);
      }
      ++tot.steps;
      tot.step_seconds += fi.step.seconds;
      tot.pressure_seconds += fi.step.ppe_seconds;
      tot.viscous_seconds += fi.step.viscous_seconds;
      tot.pressure_iterations += fi.step.ppe_iterations;
      tot.viscous_iterations += fi.step.viscous_iterations;
      tot.guarded += fi.step.guarded;
      // A stop signal during this step: it ends here, with the wall fits and the outputs below.
      tot.signal = signals ? StopSignals::requested() : 0;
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
      const bool converged = stop.converged, last = stop.last || tot.signal != 0;
      a.residual = residual;
      a.torque_change = change;
      a.stop_reason = stop.reason;
      if (tot.signal != 0 && !converged) {
        char at[96];
        std::snprintf(at, sizeof at, "angle %.2f deg (%d of %d), step %d", a.angle * 180 / std::numbers::pi, k + 1,
                      s.qs_angles, n);
        tot.interrupted_at = at;
        a.stop_reason = std::string("interrupted by ") + StopSignals::name(tot.signal) + " at step " +
                        std::to_string(n) + ", not converged";
      }
      // The wall fits (half a step's time at 8.5e3) only every 10 steps and at the last: they are
      // reported, not the monitor; the CSV repeats the last value between.
      if (n == 1 || n % 10 == 0 || last) {
        a.impeller = impeller_torque(s, st);
        if (!std::isfinite(a.impeller.drive))
          throw Error("tank quasi-static: the torque is not finite at angle " + std::to_string(k) + ", step " +
                      std::to_string(n));
        a.tank = tank_torque(s, st);
      }
      // The wall torque as the step's momentum equation sees it (tank/discrete_wall_force.hpp).
      // The step's conservative weights on this layout: the split does not solve for them again.
      if (last)
        a.wall_force = wall_force_torque(st, fp, solver.predicted(), solver.conservative_weights().pair);
      steps_csv << a.angle * 180 / std::numbers::pi << ',' << n << ',' << a.impeller.drive << ','
                << a.impeller.drive_pressure << ',' << a.impeller.drive_viscous << ',' << a.tank.total << ','
                << a.control[0].drive << ',' << a.control[1].drive << ',' << fi.max_change / tip_speed << ',' << growth
                << ',' << turn << ',' << residual << ',' << dp_max << ',' << fi.step.ppe_iterations << ','
                << fi.step.viscous_iterations << '\n';
      steps_csv.flush();
      if (o.progress && (n % 10 == 0 || n == 1))
        std::fprintf(stderr, "tank quasi-static: step %d  drive torque %.5g N m (pressure %.3g, viscous %.3g)  "
                     "tank %.5g N m  control %.5g / %.5g N m  change/10 steps %.2e  max |du| %.2e tip speed  "
                     "at r %.3g z %.3g theta %.0f deg, p there %.3g Pa  growth %.4f turn %+.3f  residual %.3e  step %.3g s\n", n, a.impeller.drive,
                     a.impeller.drive_pressure, a.impeller.drive_viscous, a.tank.total, a.control[0].drive,
                     a.control[1].drive, change, fi.max_change / tip_speed, layout[fi.max_at].head<2>().norm(),
                     layout[fi.max_at][2], std::atan2(layout[fi.max_at][1], layout[fi.max_at][0]) * 180 / std::numbers::pi,
                     st.pressure[fi.max_at], growth, turn, residual, fi.step.seconds);
      if (converged) a.steady = true;
      if (last) break;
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
    if (k + 1 == s.qs_angles || tot.signal != 0) {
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
    if (s.qs_modes > 0 && !du_prev.empty() && tot.signal == 0) {
      // Where the slowest modes sit (tank/quasi_static_modes.hpp); the solver's state is spent.
      std::vector<double> start(4 * layout.size());
      for (std::size_t i = 0; i < layout.size(); ++i) {
        for (int c = 0; c < 3; ++c) start[4 * i + c] = du_prev[i][c];
        start[4 * i + 3] = dp_prev[i];
      }
      write_quasi_static_modes(s, st, solver, layout, weight, start, k, o.out, o.progress);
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
  if (tot.signal != 0 && tot.interrupted_at.empty()) {  // the signal came as an angle converged
    char at[96];
    std::snprintf(at, sizeof at, "angle %.2f deg (%zu of %d) converged", results.back().angle * 180 / std::numbers::pi,
                  results.size(), s.qs_angles);
    tot.interrupted_at = at;
  }
  tot.seconds = since(t_run);
  write_quasi_static_summary(s, o, results, tot);
  if (tot.signal != 0) {
    if (o.progress) std::fprintf(stderr, "tank quasi-static: stopped by %s after %s; summary.json written\n",
                                 StopSignals::name(tot.signal), tot.interrupted_at.c_str());
    return tot.signal;  // no charts: the caller exits with 128 + signal
  }
  if (o.plot) run_plot_script("plot_tank.py", o.out);
  return 0;
}

}  // namespace pamg::mps::tank
