#include "tank/run.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "pamg/error.hpp"
#include "pamg/io.hpp"
#include "pamg/particles/mirrors.hpp"
#include "pamg/particles/output.hpp"
#include "common/resources.hpp"
#include "common/run_script.hpp"
#include "flow/memory.hpp"
#include "flow/projection.hpp"
#include "tank/checkpoint.hpp"
#include "tank/diagnostics.hpp"
#include "tank/driver.hpp"
#include "tank/moving_control.hpp"
#include "tank/quasi_static.hpp"

namespace pamg::mps::tank {

namespace {
constexpr const char* kRingHeader =
    "step,revolutions,band,uniform,band_wide,uniform_wide,in_solid,crossed,pushed,density_error";
// moving.csv, one row per step (the driver's n, as torque.csv's rows): the step's solves, how
// much the pressure moved (dp_max = max |p^{n+1} - p^n| per particle, p_max = max |p|), and the
// control cylinders' torque route with the convective flux and the angular momentum inside
// (tank/moving_control.hpp).
constexpr const char* kMovingHeader =
    "step,revolutions,pressure_iterations,viscous_iterations,dp_max,p_max,control_torque_1,control_torque_2,"
    "convective_1,convective_2,angular_momentum_1,angular_momentum_2";

// A per-step CSV (ring.csv, moving.csv) for a run whose next row is step `first` (0 or 1: fresh;
// a resume keeps the rows of the steps before its checkpoint and drops the ones a killed run
// wrote after it).
void open_step_csv(std::ofstream& ring, const std::string& path, const char* header, long first) {
  std::vector<std::string> kept;
  if (first > 0) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      const long step = std::strtol(line.c_str(), nullptr, 10);
      if (step >= first) break;
      kept.push_back(line);
    }
  }
  ring.open(path, std::ios::trunc);
  if (!ring) throw Error("tank: cannot write '" + path + "'");
  ring << header << '\n';
  for (const auto& l : kept) ring << l << '\n';
}
}  // namespace

void prepare(const Scene& s, TankState& st, double angle, double lattice_offset) {
  FillRule fill;
  fill.offset = lattice_offset;
  prepare(s, st, angle, fill);
}

void prepare(const Scene& s, TankState& st, double angle, const FillRule& fill) {
  s.validate();
  build_tank(s, st.geometry);
  if (angle != 0.0) st.geometry.advance(angle / s.omega());
  st.spacing = s.spacing();
  const double tip_speed = std::numbers::pi * s.speed * s.swept_diameter();
  st.dt = s.courant * st.spacing / tip_speed;
  st.steps_per_revolution = static_cast<int>(std::ceil(1.0 / (s.speed * st.dt)));
  st.dt = 1.0 / (s.speed * st.steps_per_revolution);  // a whole number of steps per revolution
  st.position = fill_tank(st.geometry, st.spacing, fill);
  st.velocity.assign(st.position.size(), pp::Vec<3>::Zero());
  st.pressure.assign(st.position.size(), 0.0);
}

TorqueOptions torque_options(const Scene& s, const TankState& st) {
  TorqueOptions o;
  o.radius = s.radius * st.spacing;
  o.spacing = st.spacing;
  o.density = s.density;
  o.viscosity = s.kinematic_viscosity();
  o.axis = Eigen::Vector3d::UnitZ();
  const TankGeometry& g = st.geometry;
  o.wetted = [&g](const Eigen::Vector3d& x) { return g.clearance(x) > 0.0; };
  return o;
}

ImpellerTorque impeller_torque(const Scene& s, const TankState& st) {
  const TorqueOptions o = torque_options(s, st);
  const TankGeometry& g = st.geometry;
  const auto polygons = g.impeller_polygons();
  ImpellerTorque t;
  t.liquid_on_impeller = wall_torque(g.walls, polygons, st.position, st.velocity, st.pressure, o);
  t.drive = -t.liquid_on_impeller.total;
  t.drive_pressure = -t.liquid_on_impeller.pressure;
  t.drive_viscous = -t.liquid_on_impeller.viscous;
  t.power = power(s.speed, t.drive);
  t.power_number = power_number(t.power, s.density, s.speed, s.swept_diameter());
  return t;
}

flow::FlowParams<3> flow_params(const Scene& s, const TankState& st) {
  flow::FlowParams<3> fp;
  fp.spacing = st.spacing;
  fp.radius = s.radius;
  fp.rho = s.density;
  fp.nu = s.kinematic_viscosity();
  fp.dt = st.dt;
  // A closed tank has no free surface. A particle whose PPE row has no positive diagonal (a
  // neighbourhood torn by a passing blade, a corner) gets the flow solver's guarded row
  // (flow/ppe_rows.hpp); their count is reported (degenerate) and should stay a handful.
  fp.free_surface = false;
  // Next to the thin turning plates a few rows a step have off-diagonal sums 20-60 times their
  // diagonal (not negative, so the plain guard leaves them); the PPE's Krylov solve diverged on
  // them at 1.7e4 particles. Those below a tenth get the MPS row too (docs/tank.md).
  fp.ppe_guard_ratio = 0.1;
  fp.shifting = s.shifting;
  fp.shifting_limit = s.shifting_limit;
  fp.density_relaxation = s.density_relaxation;
  fp.wall_bc = pp::VelocityBc::no_slip;
  fp.backend = s.pressure_solver;
  fp.tolerance = s.tolerance;
  fp.fixed_cycle_coefficients = s.cycle_coefficients == "fixed";
  fp.incremental = s.incremental_pressure;
  fp.consistent_source = s.pressure_anchor == "consistent";
  fp.pressure_keep = s.pressure_keep;  // 1 unless the moving run asks for theta (the quasi-static run sets its own)
  if (s.top == Top::slip)
    throw Error("tank: geometry.top = 'slip' needs a slip condition on one polygon; the flow solver applies one "
                "condition to every wall today: use 'lid'");
  return fp;
}

std::vector<std::uint8_t> pressure_reference(const std::vector<pp::Vec<3>>& x) {
  std::vector<std::uint8_t> reference(x.size(), 0);
  std::size_t top = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    const auto& a = x[i];
    const auto& b = x[top];
    if (a[2] > b[2] + 1e-12 || (std::abs(a[2] - b[2]) <= 1e-12 && a.head<2>().norm() > b.head<2>().norm())) top = i;
  }
  if (!x.empty()) reference[top] = 1;
  return reference;
}

std::vector<std::uint8_t> nearest_particle(const std::vector<pp::Vec<3>>& x, const pp::Vec<3>& point) {
  std::vector<std::uint8_t> flag(x.size(), 0);
  std::size_t best = 0;
  for (std::size_t i = 1; i < x.size(); ++i)
    if ((x[i] - point).squaredNorm() < (x[best] - point).squaredNorm()) best = i;
  if (!x.empty()) flag[best] = 1;
  return flag;
}

void run(const Scene& s, const RunOptions& o) {
  if (s.quasi_static()) {
    run_quasi_static(s, o);
    return;
  }
  std::filesystem::create_directories(o.out);
  TankState st;
  prepare(s, st, 0.0, moving_fill(s));
  auto& g = st.geometry;
  write_obj(o.out + "/tank.obj", g.walls);
  pp::write_walls_vtu<3>(o.out + "/tank_walls.vtu", g.walls);
  const flow::FlowParams<3> fp = flow_params(s, st);
  const flow::FlowMemoryEstimate memory =
      flow::estimate_flow_memory(3, static_cast<long long>(st.position.size()), s.radius, s.pressure_solver, 1);
  if (memory.known) {
    if (o.progress) std::fprintf(stderr, "tank: expected peak memory %.3f GB (%s)\n", memory.bytes / 1e9, memory.detail.c_str());
    require_memory(memory.bytes, "the tank with " + std::to_string(st.position.size()) + " particles (" + memory.detail + ")");
  }
  flow::FlowSolver<3> solver(g.walls, fp, st.position, st.velocity);
  const auto reference = pressure_reference(st.position);
  solver.set_pressure_outlet(reference);
  // solver.pressure_anchor = "fixed_point": the pin goes, before every step, to the particle
  // nearest where the first one started (the lid corner), not with the flow.
  const pp::Vec<3> anchor_point = st.position[static_cast<std::size_t>(
      std::find(reference.begin(), reference.end(), std::uint8_t{1}) - reference.begin())];
  if (o.progress)
    std::fprintf(stderr, "tank: %zu liquid particles (l0 %.4g m), %d polygons, Re %.3g, nu %.4g m^2/s, "
                 "dt %.4g s (%d steps per revolution), at most %.3g revolutions, %s\n",
                 st.position.size(), st.spacing, static_cast<int>(g.walls.size()), s.reynolds,
                 s.kinematic_viscosity(), st.dt, st.steps_per_revolution, s.revolutions, s.pressure_solver.c_str());

  long repaired = 0, degenerate = 0;
  if (o.checkpoints) o.checkpoints->attach(solver, repaired, degenerate);
  // ring.csv: what the blades do to the liquid next to them, per step (tank/diagnostics.hpp).
  // Opened at the first step: a resumed run keeps the rows before its checkpoint's step.
  const SweptBand band(s), wide(s, st.spacing);
  std::ofstream ring;
  long step_no = -1;
  if (!o.dump_steps.empty()) {
    std::filesystem::create_directories(o.out + "/systems");
    solver.set_system_observer([&](const std::string& name, const CsrMatrix& a, std::span<const double> rhs) {
      if (std::find(o.dump_steps.begin(), o.dump_steps.end(), step_no + 1) == o.dump_steps.end()) return;
      const std::string base = o.out + "/systems/step_" + std::to_string(step_no + 1) + "_" + name;
      write_matrix_market(base + ".mtx", a.view());
      write_matrix_market_vector(base + "_rhs.mtx", std::vector<double>(rhs.begin(), rhs.end()));
    });
  }
  std::vector<pp::Vec<3>> x_last = st.position;
  double angle_last = g.impeller_angle;
  flow::FlowStepInfo last_info;
  double dp_max = 0.0, p_max = 0.0;
  std::ofstream moving;
  moving.precision(10);
  RunOptions ro = o;
  // The routes through the liquid (RunOptions::control): the stop rule and summary.json's np_re
  // read the cylinders; moving.csv gets the step's row of every term.
  ro.control = [&](long n, const TankState& state) {
    if (!moving.is_open()) open_step_csv(moving, o.out + "/moving.csv", kMovingHeader, n);
    const auto c = moving_control(s, state);
    ControlReading reading;
    reading.control = {c[0].stress.drive + c[0].convective, c[1].stress.drive + c[1].convective};
    moving << n << ',' << n * state.dt * s.speed << ',' << last_info.ppe_iterations << ','
           << last_info.viscous_iterations << ',' << dp_max << ',' << p_max << ',' << c[0].stress.drive << ','
           << c[1].stress.drive << ',' << c[0].convective << ',' << c[1].convective << ',' << c[0].angular_momentum
           << ',' << c[1].angular_momentum << '\n';
    moving.flush();
    return reading;
  };
  const FlowStep step = [&](TankState& state, double dt) {
    if (step_no < 0) {
      step_no = std::lround(solver.time() / dt);
      open_step_csv(ring, o.out + "/ring.csv", kRingHeader, step_no);
      x_last = solver.positions();  // a resumed run's first row counts no crossings
      angle_last = state.geometry.impeller_angle;
    }
    // The walls are where they are at this step's start (the driver turns the impeller after
    // the step). Particles the impeller's last turn or the last step carried into a solid go
    // back into the liquid, a quarter spacing in front of it, before the solve sees them.
    solver.walls_moved();
    std::vector<pp::Vec<3>> x = solver.positions(), u = solver.velocities();
    const long in_solid = count_in_solids(state.geometry, x);
    const long crossed = count_crossings(band, x_last, angle_last, x, state.geometry.impeller_angle);
    long moved = 0;
    for (auto& xi : x) {
      const auto y = state.geometry.push_out(xi, 0.25 * state.spacing);
      if (y != xi) xi = y, ++moved;
    }
    repaired += moved;
    if (moved > 0) solver.reset_particles(x, u);
    const long in_band = band.count(x), in_wide = wide.count(x);
    x_last = x;
    angle_last = state.geometry.impeller_angle;
    if (s.pressure_anchor == "fixed_point") solver.set_pressure_outlet(nearest_particle(x, anchor_point));
    const std::vector<double> p_before = solver.pressures();
    const auto info = solver.step();
    degenerate += info.guarded;
    last_info = info;
    dp_max = p_max = 0.0;
    for (std::size_t i = 0; i < p_before.size(); ++i) {
      dp_max = std::max(dp_max, std::abs(solver.pressures()[i] - p_before[i]));
      p_max = std::max(p_max, std::abs(solver.pressures()[i]));
    }
    ring << step_no << ',' << step_no * dt * s.speed << ',' << in_band << ',' << band.uniform_count(state.spacing) << ','
         << in_wide << ',' << wide.uniform_count(state.spacing)
         << ',' << in_solid << ',' << crossed << ',' << moved << ',' << info.density_error << '\n';
    ring.flush();
    ++step_no;
    state.position = solver.positions();
    state.velocity = solver.velocities();
    state.pressure = solver.pressures();
    return StepReport{info.ppe_iterations, info.ppe_seconds, info.viscous_iterations, info.viscous_seconds};
  };
  const auto r = drive(s, st, step, ro);
  if (o.progress)
    std::fprintf(stderr, "tank: %s after %.3g revolutions (%ld steps, %.1f s): the impeller's wall fits at the last step Np %.4g, Np Re %.4g; "
                 "%ld particle moves back into the liquid, %ld particle-steps with a guarded PPE row\n",
                 r.steady ? "steady" : "NOT steady", r.revolutions, r.steps, r.seconds, r.power_number,
                 r.power_number * s.reynolds, repaired, degenerate);
  if (o.plot) run_plot_script("plot_tank.py", o.out);
}

}  // namespace pamg::mps::tank
