#include "tank/driver.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pamg/error.hpp"
#include "pamg/particles/output.hpp"
#include "tank/checkpoint.hpp"

namespace pamg::mps::tank {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

DriveResult drive(const Scene& s, TankState& st, const FlowStep& step, const RunOptions& o) {
  if (!step) throw Error("tank: drive needs a flow step");
  std::filesystem::create_directories(o.out);
  std::ofstream csv;
  SteadyTorque steady(s.steady_tolerance);
  DriveResult r;
  double pressure_seconds = 0.0, viscous_seconds = 0.0, step_seconds = 0.0;
  long pressure_iterations = 0, viscous_iterations = 0;
  // Checkpoints (tank/checkpoint.hpp): a resumed run restores these and appends to torque.csv.
  const DriveLoop loop{steady, r, pressure_seconds, viscous_seconds, step_seconds, pressure_iterations, viscous_iterations};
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
    if (o.after_step) o.after_step(n, st);
    steady.add(rev, tq.drive);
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
    if (o.progress && (n % std::max(1, st.steps_per_revolution / 10) == 0 || n == max_steps))
      std::fprintf(stderr, "tank: revolution %.2f  torque %.5g N m (pressure %.3g, viscous %.3g)  Np %.4g  "
                   "change/rev %.3g  step %.3g s\n", rev, tq.drive, tq.drive_pressure, tq.drive_viscous,
                   tq.power_number, steady.change(), t_step);
    const bool stop = o.checkpoints && o.checkpoints->after_step(n, rev, tq.drive, st, loop);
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
  nlohmann::ordered_json j = {
      {"particles", st.position.size()},
      {"polygons", st.geometry.walls.size()},
      {"reynolds", s.reynolds},
      {"power_number", r.power_number},
      {"np_re", r.power_number * s.reynolds},
      {"revolutions", r.revolutions},
      {"seconds", r.seconds},
      {"seconds_per_step", step_seconds / steps},
      {"steady", r.steady},
      {"steady_tolerance", s.steady_tolerance},
      {"steps", r.steps},
      {"torque", r.torque},
      {"pressure_iterations", static_cast<double>(pressure_iterations) / steps},
      {"pressure_share", pressure_seconds / share_base},
      {"viscous_iterations", static_cast<double>(viscous_iterations) / steps},
      {"viscous_share", viscous_seconds / share_base},
      {"spacing", st.spacing},
      {"dt", st.dt},
      {"threads", omp_get_max_threads()},
      {"cycle_coefficients", s.cycle_coefficients},
      {"incremental_pressure", s.incremental_pressure},
      {"pressure_keep", s.pressure_keep}};
  if (o.checkpoints) o.checkpoints->annotate(j, r);
  std::ofstream(o.out + "/summary.json") << j.dump(2) << "\n";
  // The last field, for the pictures (scripts/plot_tank.py) and restarts.
  pp::ParticleSet<3> last;
  last.reserve(st.position.size());
  for (std::size_t i = 0; i < st.position.size(); ++i) last.add(st.position[i], pp::Kind::fluid, st.velocity[i], st.pressure[i]);
  pp::write_csv<3>(o.out + "/liquid_final.csv", last);
  return r;
}

}  // namespace pamg::mps::tank
