#include "tank/driver.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "pamg/error.hpp"
#include "pamg/particles/output.hpp"
#include "tank/balance.hpp"
#include "tank/checkpoint.hpp"

namespace pamg::mps::tank {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

double TorqueRecords::last_revolution_mean(const std::vector<double>& v) const {
  if (v.empty() || v.size() != revolutions.size()) return std::numeric_limits<double>::quiet_NaN();
  const double from = revolutions.back() - 1.0 + 1e-9;
  double sum = 0.0;
  long count = 0;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (revolutions[k] > from) sum += v[k], ++count;
  return sum / static_cast<double>(count);  // count >= 1: the last record is in
}

DriveResult drive(const Scene& s, TankState& st, const FlowStep& step, const RunOptions& o) {
  if (!step) throw Error("tank: drive needs a flow step");
  std::filesystem::create_directories(o.out);
  std::ofstream csv;
  SteadyTorque steady(s.steady_tolerance);
  DriveResult r;
  TorqueRecords records;
  double pressure_seconds = 0.0, viscous_seconds = 0.0, step_seconds = 0.0;
  long pressure_iterations = 0, viscous_iterations = 0;
  // Checkpoints (tank/checkpoint.hpp): a resumed run restores these and appends to torque.csv.
  const DriveLoop loop{steady, r, pressure_seconds, viscous_seconds, step_seconds, pressure_iterations, viscous_iterations,
                       records};
  const long first = o.checkpoints ? o.checkpoints->begin(st, loop, csv) : 1;
  if (!csv.is_open()) {
    csv.open(o.out + "/torque.csv");
    if (!csv) throw Error("tank: cannot write '" + o.out + "/torque.csv'");
    csv << "t,revolutions,torque,pressure,viscous,Np\n";
  }
  csv.precision(10);
  const auto t_run = Clock::now();
  const long max_steps = static_cast<long>(std::ceil(s.revolutions * st.steps_per_revolution - 1e-9));
  for (long n = first; n <= max_steps; ++n) {
    const auto t0 = Clock::now();
    // The liquid moves with the walls where they are at the step's start, then the impeller
    // turns: both end at t + dt together. The other order (turn first, then solve) has every
    // particle within a step's blade travel (up to courant l0 at the tips) of a blade's front
    // face overrun during the solve: inside the blade or behind it (docs/tank.md, "The dry ring").
    const StepReport rep = step(st, st.dt);
    st.geometry.advance(st.dt);
    const double t_step = since(t0);
    step_seconds += t_step;
    pressure_seconds += rep.pressure_seconds;
    viscous_seconds += rep.viscous_seconds;
    pressure_iterations += rep.pressure_iterations;
    viscous_iterations += rep.viscous_iterations;
    const auto tq = impeller_torque(s, st);
    if (!std::isfinite(tq.drive)) throw Error("tank: the torque is not finite at step " + std::to_string(n));
    const double t = n * st.dt, rev = t * s.speed;
    csv << t << ',' << rev << ',' << tq.drive << ',' << tq.drive_pressure << ',' << tq.drive_viscous << ','
        << tq.power_number << '\n';
    csv.flush();  // an interrupted run keeps what it computed
    records.revolutions.push_back(rev);
    records.wall.push_back(tq.drive);
    // The stop rule's torque: the cylinders' mean when the run reads them (the wall fits on the
    // thin plates are off by 2-3x, docs/tank.md session 13), else the impeller's wall fits.
    if (o.control) {
      const ControlReading c = o.control(n, st);
      if (!std::isfinite(c.control[0]) || !std::isfinite(c.control[1]))
        throw Error("tank: the control cylinders' torque is not finite at step " + std::to_string(n));
      records.control_1.push_back(c.control[0]);
      records.control_2.push_back(c.control[1]);
    }
    const double watched = records.watched(records.wall.size() - 1);
    if (o.after_step) o.after_step(n, st);
    steady.add(rev, watched);
    if (s.vtu_per_revolution > 0 && n % std::max(1, st.steps_per_revolution / s.vtu_per_revolution) == 0) {
      pp::ParticleSet<3> frame;
      for (std::size_t i = 0; i < st.position.size(); ++i)
        frame.add(st.position[i], pp::Kind::fluid, st.velocity[i], st.pressure[i]);
      char name[64];
      std::snprintf(name, sizeof name, "/liquid_%04ld.vtu", n);
      pp::write_vtu<3>(o.out + name, frame);
    }
    r.steps = n;
    r.revolutions = rev;
    r.torque = tq.drive;
    r.power_number = tq.power_number;
    // The wall fits' torque and parts, then (when the run reads them) the cylinders' torque that
    // np_re and the stop rule's change/rev follow.
    if (o.progress && (n % std::max(1, st.steps_per_revolution / 10) == 0 || n == max_steps)) {
      std::fprintf(stderr, "tank: revolution %.2f  torque %.5g N m (pressure %.3g, viscous %.3g)  Np %.4g  ", rev,
                   tq.drive, tq.drive_pressure, tq.drive_viscous, tq.power_number);
      if (o.control) std::fprintf(stderr, "control %.5g N m  ", watched);
      std::fprintf(stderr, "change/rev %.3g  step %.3g s\n", steady.change(), t_step);
    }
    const bool stop = o.checkpoints && o.checkpoints->after_step(n, rev, st, loop);
    if (steady.steady()) {
      r.steady = true;
      break;
    }
    if (stop) break;  // a signal: the checkpoint is written
  }
  r.seconds = since(t_run);
  if (o.checkpoints) o.checkpoints->end(st, loop);
  const double steps = static_cast<double>(std::max(1L, r.steps));
  const double share_base = step_seconds > 0.0 ? step_seconds : 1.0;
  // Np per N m of drive torque; the routes' torques are means over the last revolution.
  const double np_of = power_number(power(s.speed, 1.0), s.density, s.speed, s.swept_diameter());
  const bool control = !records.control_1.empty();
  const double wall = records.last_revolution_mean(records.wall);
  const double c1 = records.last_revolution_mean(records.control_1), c2 = records.last_revolution_mean(records.control_2);
  const double torque = control ? 0.5 * (c1 + c2) : r.torque, np = control ? torque * np_of : r.power_number;
  nlohmann::ordered_json j = {
      {"particles", st.position.size()},
      {"polygons", st.geometry.walls.size()},
      {"reynolds", s.reynolds},
      {"power_number", np},
      {"np_re", np * s.reynolds},
      {"revolutions", r.revolutions},
      {"seconds", r.seconds},
      {"seconds_per_step", step_seconds / steps},
      {"steady", r.steady},
      {"steady_tolerance", s.steady_tolerance},
      {"steps", r.steps},
      {"torque", torque},
      {"pressure_iterations", static_cast<double>(pressure_iterations) / steps},
      {"pressure_share", pressure_seconds / share_base},
      {"viscous_iterations", static_cast<double>(viscous_iterations) / steps},
      {"viscous_share", viscous_seconds / share_base},
      {"spacing", st.spacing},
      {"dt", st.dt},
      {"threads", omp_get_max_threads()},
      {"cycle_coefficients", s.cycle_coefficients},
      {"incremental_pressure", s.incremental_pressure},
      {"pressure_keep", s.pressure_keep},
      {"pressure_anchor", s.pressure_anchor},
      {"np_re_route", control ? "control cylinders (mean of np_re_control: stress route + convective flux, each the "
                                "mean over the last revolution)"
                              : "impeller wall fits (the last step)"},
      {"steady_route", control ? "control cylinders (the mean of both, stress route + convective flux)"
                               : "impeller wall fits"},
      {"np_re_wall", wall * np_of * s.reynolds},
      {"np_re_wall_last", r.power_number * s.reynolds},
      {"torque_wall", wall},
      {"torque_wall_last", r.torque}};
  if (control) {
    // At the last step only (the wall fits over the tank cost half a flow step at 8.5e3).
    const double tank = tank_torque(s, st).total;
    j["np_re_control"] = {c1 * np_of * s.reynolds, c2 * np_of * s.reynolds};
    j["np_re_tank"] = tank * np_of * s.reynolds;
    j["torque_tank"] = tank;
  }
  if (o.checkpoints) o.checkpoints->annotate(j, r);
  if (o.progress && r.steps > 0)
    std::fprintf(stderr, "tank: Np Re %.4g (%s); the impeller's wall fits %.4g over the last revolution\n",
                 np * s.reynolds, control ? "through the control cylinders" : "the impeller's wall fits, last step",
                 wall * np_of * s.reynolds);
  std::ofstream(o.out + "/summary.json") << j.dump(2) << "\n";
  // The last field, for the pictures (scripts/plot_tank.py) and restarts.
  pp::ParticleSet<3> last;
  last.reserve(st.position.size());
  for (std::size_t i = 0; i < st.position.size(); ++i) last.add(st.position[i], pp::Kind::fluid, st.velocity[i], st.pressure[i]);
  pp::write_csv<3>(o.out + "/liquid_final.csv", last);
  return r;
}

}  // namespace pamg::mps::tank
