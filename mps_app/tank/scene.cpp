#include "tank/scene.hpp"

#include <cmath>
#include <numbers>
#include <numeric>
#include <sstream>

#include "common/toml_scene.hpp"
#include "flow/conservative_gradient.hpp"
#include "flow/keep_rows.hpp"
#include "pamg/backend.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::tank {

std::string to_string(Top t) { return t == Top::lid ? "lid" : "slip"; }

double Scene::omega() const { return 2.0 * std::numbers::pi * speed; }

double Scene::symmetry_period() const {
  return 2.0 * std::numbers::pi / std::lcm(blades, std::max(1, baffles));
}

double Scene::spacing() const {
  // The liquid's volume without the (small) solids: l0^3 per particle.
  const double volume = std::numbers::pi / 4.0 * T() * T() * H();
  return std::cbrt(volume / std::max(particles, 1));
}

namespace {
template <class T>
void require(bool ok, const char* key, T value, const std::string& rule) {
  if (ok) return;
  std::ostringstream m;
  m << "tank: " << key << " = " << value << " is out of range (" << rule << ")";
  throw Error(m.str());
}

void require_backend(const std::string& name, const char* key) {
  for (const auto& n : backend_names())
    if (n == name) return;
  std::string list;
  for (const auto& n : backend_names()) list += (list.empty() ? "" : ", ") + n;
  throw Error(std::string("tank: ") + key + " = '" + name + "' is not one of " + list);
}
}  // namespace

void Scene::validate() const {
  // Sizes first, each on its own: a negative or zero size is named before anything derived.
  require(tank_diameter > 0 && std::isfinite(tank_diameter), "geometry.tank_diameter", tank_diameter, "> 0 m");
  require(liquid_height > 0 && liquid_height <= 10, "geometry.liquid_height", liquid_height, "(0, 10] T");
  require(tank_sides >= 8 && tank_sides <= 4096, "geometry.tank_sides", tank_sides, "8 to 4096");
  require(baffles >= 0 && baffles <= 16, "geometry.baffles", baffles, "0 to 16");
  require(baffle_width > 0 && baffle_width < 0.5, "geometry.baffle_width", baffle_width, "(0, 0.5) T");
  require(baffle_thickness > 0 && baffle_thickness < 0.1, "geometry.baffle_thickness", baffle_thickness,
          "(0, 0.1) T");
  require(impeller_diameter > 0 && impeller_diameter < 1, "geometry.impeller_diameter", impeller_diameter,
          "(0, 1) T");
  require(clearance > 0 && clearance < liquid_height, "geometry.clearance", clearance, "(0, liquid_height) T");
  require(disk_diameter > 0 && disk_diameter <= 1, "geometry.disk_diameter", disk_diameter, "(0, 1] D");
  require(disk_thickness > 0 && disk_thickness < 0.5, "geometry.disk_thickness", disk_thickness, "(0, 0.5) D");
  require(disk_sides >= 6 && disk_sides <= 1024, "geometry.disk_sides", disk_sides, "6 to 1024");
  require(blades >= 1 && blades <= 24, "geometry.blades", blades, "1 to 24");
  require(blade_height > 0 && blade_height < 1, "geometry.blade_height", blade_height, "(0, 1) D");
  require(blade_length > 0 && blade_length < disk_diameter, "geometry.blade_length", blade_length,
          "(0, disk_diameter) D: centred on the disk's rim, the blade must not reach the axis");
  require(blade_thickness > 0 && blade_thickness < 0.2, "geometry.blade_thickness", blade_thickness, "(0, 0.2) D");
  require(hub_diameter > 0 && hub_diameter < disk_diameter, "geometry.hub_diameter", hub_diameter,
          "(0, disk_diameter) D");
  require(hub_height > disk_thickness && hub_height < 2, "geometry.hub_height", hub_height,
          "(disk_thickness, 2) D");
  require(hub_sides >= 6 && hub_sides <= 1024, "geometry.hub_sides", hub_sides, "6 to 1024");
  require(shaft_diameter > 0 && shaft_diameter <= hub_diameter, "geometry.shaft_diameter", shaft_diameter,
          "(0, hub_diameter] D");
  require(shaft_sides >= 3 && shaft_sides <= 1024, "geometry.shaft_sides", shaft_sides, "3 to 1024");

  // How the parts fit. The blades' outer half must fit in the gap between the disk's rim and
  // the baffles (or the wall), with room for fluid between tip and wall.
  const double wall = 0.5 * T() - (baffles > 0 ? baffle_width * T() : 0.0);
  const double rim = 0.5 * disk_diameter * D();
  const double gap = wall - rim;
  {
    std::ostringstream rule;
    rule << "the blade's outer half " << 0.5 * blade_length * D() << " m is longer than the gap "
         << gap << " m from the disk's rim to the " << (baffles > 0 ? "baffles" : "wall");
    require(0.5 * blade_length * D() < gap, "geometry.blade_length", blade_length, rule.str());
  }
  require(rim < wall, "geometry.disk_diameter", disk_diameter, "the disk must end inside the baffles");
  const double c = clearance * T();
  const double low = std::max(0.5 * blade_height, 0.5 * hub_height) * D();
  require(c - low > 0, "geometry.clearance", clearance, "the blades and hub must clear the bottom");
  require(c + low < H(), "geometry.clearance", clearance, "the blades and hub must stay below the top");

  require(density > 0 && std::isfinite(density), "fluid.density", density, "> 0 kg/m^3");
  require(speed > 0 && std::isfinite(speed), "fluid.speed", speed, "> 0 rev/s");
  require(reynolds > 0 && reynolds <= 10, "fluid.reynolds", reynolds,
          "(0, 10]: the laminar regime where Np Re = Kp holds");
  require(particles >= 1000 && particles <= 50'000'000, "particles.particles", particles, "1e3 to 5e7");
  require(radius > 1.5 && radius <= 5, "particles.radius", radius, "(1.5, 5] l0");
  require(shifting >= 0 && shifting <= 0.5, "particles.shifting", shifting, "[0, 0.5]");
  require(shifting_limit >= 0 && shifting_limit <= 1, "particles.shifting_limit", shifting_limit, "[0, 1]");
  require(density_relaxation >= 0 && density_relaxation <= 1, "particles.density_relaxation", density_relaxation,
          "[0, 1]");
  if (fill != "lattice" && fill != "conforming")
    throw Error("tank: particles.fill = '" + fill + "' is not one of lattice, conforming");
  require(revolutions > 0 && revolutions <= 1000, "run.revolutions", revolutions, "(0, 1000]");
  require(steady_tolerance > 0 && steady_tolerance < 1, "run.steady_tolerance", steady_tolerance, "(0, 1)");
  require(courant > 0 && courant <= 2, "run.courant", courant, "(0, 2]");
  require_backend(pressure_solver, "solver.pressure_solver");
  require_backend(viscosity_solver, "solver.viscosity_solver");
  require(tolerance > 0 && tolerance < 1, "solver.tolerance", tolerance, "(0, 1)");
  if (viscosity_solver != pressure_solver)
    throw Error("tank: solver.viscosity_solver = '" + viscosity_solver + "' differs from solver.pressure_solver = '" +
                pressure_solver + "': the flow solver takes one backend for both solves");
  if (cycle_coefficients != "adaptive" && cycle_coefficients != "fixed")
    throw Error("tank: solver.cycle_coefficients = '" + cycle_coefficients + "' is not one of adaptive, fixed");
  if (mode != "moving" && mode != "quasi_static")
    throw Error("tank: solver.mode = '" + mode + "' is not one of moving, quasi_static");
  require(pressure_keep >= 0 && pressure_keep <= 1, "solver.pressure_keep", pressure_keep, "[0, 1]");
  if (pressure_keep < 1 && !incremental_pressure)
    throw Error("tank: solver.pressure_keep = " + std::to_string(pressure_keep) +
                " keeps a fraction of the last pressure, which only the incremental step has: it needs "
                "solver.incremental_pressure = true");
  if (pressure_anchor != "particle" && pressure_anchor != "fixed_point" && pressure_anchor != "consistent")
    throw Error("tank: solver.pressure_anchor = '" + pressure_anchor + "' is not one of particle, fixed_point, consistent");
  if (pressure_anchor != "particle" && mode == "quasi_static")
    throw Error("tank: solver.pressure_anchor = '" + pressure_anchor + "' is the moving run's; the quasi-static run "
                "pins its pressure at the particle nearest a point in the bulk and takes quasi_static.pressure_anchor");
  if (pressure_keep < 1 && mode == "quasi_static")
    throw Error("tank: solver.pressure_keep = " + std::to_string(pressure_keep) +
                " is the moving run's; the quasi-static run takes quasi_static.pressure_keep");
  require(qs_angles >= 1 && qs_angles <= 360, "quasi_static.angles", qs_angles, "1 to 360");
  require(qs_first_angle >= 0 && qs_first_angle < qs_angles, "quasi_static.first_angle", qs_first_angle,
          "0 to quasi_static.angles - 1");
  require(qs_dt > 0 && qs_dt <= 1000, "quasi_static.dt", qs_dt, "(0, 1000] l0^2/nu");
  require(qs_max_steps >= 1 && qs_max_steps <= 100000, "quasi_static.max_steps", qs_max_steps, "1 to 100000");
  require(qs_min_steps >= 1 && qs_min_steps <= qs_max_steps, "quasi_static.min_steps", qs_min_steps,
          "1 to quasi_static.max_steps");
  require(qs_tolerance > 0 && qs_tolerance < 1, "quasi_static.tolerance", qs_tolerance, "(0, 1)");
  require(qs_lattice_offset >= 0 && qs_lattice_offset < 1, "quasi_static.lattice_offset", qs_lattice_offset, "[0, 1)");
  if (qs_acceleration != "none" && qs_acceleration != "anderson")
    throw Error("tank: quasi_static.acceleration = '" + qs_acceleration + "' is not one of none, anderson");
  require(qs_anderson_depth >= 1 && qs_anderson_depth <= 200, "quasi_static.anderson_depth", qs_anderson_depth, "1 to 200");
  require(qs_residual_tolerance > 0 && qs_residual_tolerance < 1, "quasi_static.residual_tolerance",
          qs_residual_tolerance, "(0, 1)");
  if (qs_fill != "conforming" && qs_fill != "lattice")
    throw Error("tank: quasi_static.fill = '" + qs_fill + "' is not one of conforming, lattice");
  require(qs_fill_min_spacing >= 0.3 && qs_fill_min_spacing <= 0.95, "quasi_static.fill_min_spacing",
          qs_fill_min_spacing, "[0.3, 0.95] l0");
  require(qs_pressure_keep >= 0 && qs_pressure_keep <= 1, "quasi_static.pressure_keep", qs_pressure_keep, "[0, 1]");
  if (qs_increment_wall != "neumann" && qs_increment_wall != "consistent")
    throw Error("tank: quasi_static.increment_wall = '" + qs_increment_wall + "' is not one of neumann, consistent");
  require(qs_stabilisation >= 0 && qs_stabilisation < 1000, "quasi_static.stabilisation", qs_stabilisation,
          "[0, 1000) l0^2/mu");
  if (qs_stabilisation_rows != "all" && qs_stabilisation_rows != "interior")
    throw Error("tank: quasi_static.stabilisation_rows = '" + qs_stabilisation_rows + "' is not one of all, interior");
  if (qs_stabilisation_form != "laplacian" && qs_stabilisation_form != "difference")
    throw Error("tank: quasi_static.stabilisation_form = '" + qs_stabilisation_form +
                "' is not one of laplacian, difference");
  flow::keep_rows_from(qs_pressure_keep_rows, "tank: quasi_static.pressure_keep_rows");
  require(qs_pressure_keep_distance >= 0 && qs_pressure_keep_distance <= 100, "quasi_static.pressure_keep_distance",
          qs_pressure_keep_distance, "[0, 100] l0");
  require(qs_modes >= 0 && qs_modes <= 500, "quasi_static.modes", qs_modes, "0 to 500");
  if (qs_pressure_anchor != "particle" && qs_pressure_anchor != "consistent")
    throw Error("tank: quasi_static.pressure_anchor = '" + qs_pressure_anchor + "' is not one of particle, consistent");
  flow::pressure_force_from(qs_pressure_force, "tank: quasi_static.pressure_force");
  require(vtu_per_revolution >= 0 && vtu_per_revolution <= 1000, "output.vtu_per_revolution",
          vtu_per_revolution, "0 to 1000");
  // The thinnest gap must hold fluid particles: between the blade tip and the baffles.
  const double l0 = spacing();
  require(gap - 0.5 * blade_length * D() > 0.5 * l0, "particles.particles", particles,
          "too few: the gap between the blade tips and the baffles is under half a spacing");
}

namespace {
Scene from_toml(TomlScene& t) {
  Scene s;
  t.read("geometry", "tank_diameter", s.tank_diameter);
  t.read("geometry", "liquid_height", s.liquid_height);
  t.read("geometry", "tank_sides", s.tank_sides);
  t.read("geometry", "baffles", s.baffles);
  t.read("geometry", "baffle_width", s.baffle_width);
  t.read("geometry", "baffle_thickness", s.baffle_thickness);
  t.read("geometry", "impeller_diameter", s.impeller_diameter);
  t.read("geometry", "clearance", s.clearance);
  t.read("geometry", "disk_diameter", s.disk_diameter);
  t.read("geometry", "disk_thickness", s.disk_thickness);
  t.read("geometry", "disk_sides", s.disk_sides);
  t.read("geometry", "blades", s.blades);
  t.read("geometry", "blade_height", s.blade_height);
  t.read("geometry", "blade_length", s.blade_length);
  t.read("geometry", "blade_thickness", s.blade_thickness);
  t.read("geometry", "hub_diameter", s.hub_diameter);
  t.read("geometry", "hub_height", s.hub_height);
  t.read("geometry", "hub_sides", s.hub_sides);
  t.read("geometry", "shaft_diameter", s.shaft_diameter);
  t.read("geometry", "shaft_sides", s.shaft_sides);
  std::string top = to_string(s.top);
  t.read("geometry", "top", top);
  if (top == "lid") s.top = Top::lid;
  else if (top == "slip") s.top = Top::slip;
  else throw Error("tank: geometry.top = '" + top + "' is not one of lid, slip");
  t.read("fluid", "density", s.density);
  t.read("fluid", "speed", s.speed);
  t.read("fluid", "reynolds", s.reynolds);
  t.read("particles", "particles", s.particles);
  t.read("particles", "radius", s.radius);
  t.read("particles", "shifting", s.shifting);
  t.read("particles", "shifting_limit", s.shifting_limit);
  t.read("particles", "density_relaxation", s.density_relaxation);
  t.read("particles", "fill", s.fill);
  t.read("run", "revolutions", s.revolutions);
  t.read("run", "steady_tolerance", s.steady_tolerance);
  t.read("run", "courant", s.courant);
  t.read("solver", "pressure_solver", s.pressure_solver);
  t.read("solver", "viscosity_solver", s.viscosity_solver);
  t.read("solver", "tolerance", s.tolerance);
  t.read("solver", "cycle_coefficients", s.cycle_coefficients);
  t.read("solver", "incremental_pressure", s.incremental_pressure);
  t.read("solver", "pressure_keep", s.pressure_keep);
  t.read("solver", "pressure_anchor", s.pressure_anchor);
  t.read("solver", "mode", s.mode);
  t.read("quasi_static", "angles", s.qs_angles);
  t.read("quasi_static", "first_angle", s.qs_first_angle);
  t.read("quasi_static", "dt", s.qs_dt);
  t.read("quasi_static", "max_steps", s.qs_max_steps);
  t.read("quasi_static", "min_steps", s.qs_min_steps);
  t.read("quasi_static", "tolerance", s.qs_tolerance);
  t.read("quasi_static", "lattice_offset", s.qs_lattice_offset);
  t.read("quasi_static", "acceleration", s.qs_acceleration);
  t.read("quasi_static", "anderson_depth", s.qs_anderson_depth);
  t.read("quasi_static", "residual_tolerance", s.qs_residual_tolerance);
  t.read("quasi_static", "fill", s.qs_fill);
  t.read("quasi_static", "fill_min_spacing", s.qs_fill_min_spacing);
  t.read("quasi_static", "pressure_keep", s.qs_pressure_keep);
  t.read("quasi_static", "increment_wall", s.qs_increment_wall);
  t.read("quasi_static", "stabilisation", s.qs_stabilisation);
  t.read("quasi_static", "stabilisation_rows", s.qs_stabilisation_rows);
  t.read("quasi_static", "stabilisation_form", s.qs_stabilisation_form);
  t.read("quasi_static", "pressure_keep_rows", s.qs_pressure_keep_rows);
  t.read("quasi_static", "pressure_keep_distance", s.qs_pressure_keep_distance);
  t.read("quasi_static", "modes", s.qs_modes);
  t.read("quasi_static", "pressure_anchor", s.qs_pressure_anchor);
  t.read("quasi_static", "pressure_force", s.qs_pressure_force);
  t.read("output", "vtu_per_revolution", s.vtu_per_revolution);
  t.finish();
  try {
    s.validate();
  } catch (const Error& e) {
    throw Error(t.source() + ": " + e.what());
  }
  return s;
}
}  // namespace

Scene load_scene(const std::string& path) {
  auto t = TomlScene::from_file(path);
  return from_toml(t);
}

Scene parse_scene(const std::string& text, const std::string& source_name) {
  auto t = TomlScene::from_string(text, source_name);
  return from_toml(t);
}

}  // namespace pamg::mps::tank
