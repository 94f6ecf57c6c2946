#include "tank/discrete_wall_force.hpp"

#include "flow/keep_rows.hpp"
#include "flow/wall_force.hpp"
#include "tank/impeller_parts.hpp"
#include "tank/torque.hpp"

namespace pamg::mps::tank {

flow::FlowParams<3> frozen_flow_params(const Scene& s, const TankState& st) {
  flow::FlowParams<3> fp = flow_params(s, st);
  // Fixed particles: nothing to shift, no density error to restore (a constant source would
  // pile up in the incremental pressure); the pseudo-time step in l0^2/nu.
  fp.incremental = true;
  fp.pressure_keep = s.qs_pressure_keep;
  fp.consistent_increment = s.qs_increment_wall == "consistent";
  fp.consistent_source = s.qs_pressure_anchor == "consistent";  // the bulk pin only sets the level
  fp.pressure_force = flow::pressure_force_from(s.qs_pressure_force, "quasi_static.pressure_force");
  fp.pressure_stabilisation = s.qs_stabilisation;
  fp.stabilisation_interior = s.qs_stabilisation_rows == "interior";
  fp.stabilisation_difference = s.qs_stabilisation_form == "difference";
  fp.pressure_keep_rows = flow::keep_rows_from(s.qs_pressure_keep_rows, "quasi_static.pressure_keep_rows");
  fp.pressure_keep_distance = s.qs_pressure_keep_distance;
  fp.shifting = 0.0;
  fp.density_relaxation = 0.0;
  fp.dt = s.qs_dt * st.spacing * st.spacing / fp.nu;
  return fp;
}

WallForceTorque wall_force_torque(const TankState& st, const flow::FlowParams<3>& fp,
                                  std::span<const pp::Vec<3>> predicted,
                                  std::span<const pp::Vec<3>> conservative_pairs) {
  const TankGeometry& g = st.geometry;
  const double volume = st.spacing * st.spacing * st.spacing;
  const auto split = flow::wall_force_split(g.walls, fp, st.position, st.velocity, predicted, st.pressure, volume,
                                              conservative_pairs);
  const pp::Vec<3> centre = pp::Vec<3>::Zero(), axis = pp::Vec<3>::UnitZ();
  const auto pressure = [&](const flow::ForceAndMoment& f) {
    return flow::axial_moment(f.pressure_force, f.pressure_moment, centre, axis);
  };
  const auto viscous = [&](const flow::ForceAndMoment& f) {
    return flow::axial_moment(f.viscous_force, f.viscous_moment, centre, axis);
  };
  WallForceTorque t;
  t.mirrors = split.mirrors;
  t.guarded = split.guarded;
  t.predicted = !predicted.empty();
  for (index_t q = 0; q < g.walls.size(); ++q) {
    const auto& f = split.polygon[static_cast<std::size_t>(q)];
    const double sym = pressure(split.polygon_symmetric[static_cast<std::size_t>(q)]);
    if (g.walls.body_of_polygon(q) == g.impeller_body) {
      t.drive_pressure += pressure(f), t.drive_viscous += viscous(f);
      t.drive_pressure_symmetric += sym;
      t.drive_per_pressure_level += pressure(split.polygon_unit[static_cast<std::size_t>(q)]);
      t.drive_viscous_frame += viscous(f) - viscous(split.polygon_rigid[static_cast<std::size_t>(q)]);
      const auto& w = split.polygon_at_wall[static_cast<std::size_t>(q)];
      t.drive_pressure_at_wall += pressure(w), t.drive_viscous_at_wall += viscous(w);
      t.drive_viscous_frame_at_wall += viscous(w) - viscous(split.polygon_rigid_at_wall[static_cast<std::size_t>(q)]);
    } else {
      t.tank_pressure -= pressure(f), t.tank_viscous -= viscous(f);
      t.tank_pressure_symmetric -= sym;
    }
  }
  t.drive = t.drive_pressure + t.drive_viscous;
  t.tank = t.tank_pressure + t.tank_viscous;
  t.liquid_pressure = pressure(split.liquid);
  t.liquid_viscous = viscous(split.liquid);
  t.liquid_symmetric = pressure(split.liquid_symmetric);
  t.self_symmetric = pressure(split.self_symmetric);
  t.gravity = flow::axial_moment(split.gravity_force, split.gravity_moment, centre, axis);
  t.residue = t.drive - t.tank + t.liquid_pressure + t.liquid_viscous + t.gravity;
  for (const auto& [name, list] : impeller_part_polygons(g)) {
    double a = 0.0, b = 0.0, sym = 0.0, frame = 0.0;
    for (index_t q : list) {
      frame += viscous(split.polygon[static_cast<std::size_t>(q)]) - viscous(split.polygon_rigid[static_cast<std::size_t>(q)]);
      a += pressure(split.polygon[static_cast<std::size_t>(q)]);
      b += viscous(split.polygon[static_cast<std::size_t>(q)]);
      sym += pressure(split.polygon_symmetric[static_cast<std::size_t>(q)]);
    }
    t.parts.emplace_back(name, std::pair{a, b});
    t.parts_symmetric.emplace_back(name, sym);
    t.parts_viscous_frame.emplace_back(name, frame);
  }
  return t;
}

WallForceTorque mean_wall_force(const std::vector<WallForceTorque>& per_angle) {
  WallForceTorque m;
  if (per_angle.empty()) return m;
  const double w = 1.0 / static_cast<double>(per_angle.size());
  m.parts = per_angle.front().parts;
  for (auto& [name, pv] : m.parts) pv = {0.0, 0.0};
  m.predicted = true;
  for (const auto& a : per_angle) {
    m.drive += w * a.drive, m.drive_pressure += w * a.drive_pressure, m.drive_viscous += w * a.drive_viscous;
    m.tank += w * a.tank, m.tank_pressure += w * a.tank_pressure, m.tank_viscous += w * a.tank_viscous;
    m.liquid_pressure += w * a.liquid_pressure, m.liquid_viscous += w * a.liquid_viscous;
    m.gravity += w * a.gravity, m.residue += w * a.residue;
    for (std::size_t k = 0; k < m.parts.size() && k < a.parts.size(); ++k)
      m.parts[k].second.first += w * a.parts[k].second.first, m.parts[k].second.second += w * a.parts[k].second.second;
    m.drive_pressure_symmetric += w * a.drive_pressure_symmetric, m.tank_pressure_symmetric += w * a.tank_pressure_symmetric;
    m.liquid_symmetric += w * a.liquid_symmetric, m.self_symmetric += w * a.self_symmetric;
    m.drive_per_pressure_level += w * a.drive_per_pressure_level;
    m.drive_viscous_frame += w * a.drive_viscous_frame;
    m.drive_pressure_at_wall += w * a.drive_pressure_at_wall, m.drive_viscous_at_wall += w * a.drive_viscous_at_wall;
    m.drive_viscous_frame_at_wall += w * a.drive_viscous_frame_at_wall;
    if (m.parts_viscous_frame.empty()) {
      m.parts_viscous_frame = a.parts_viscous_frame;
      for (auto& [name, v] : m.parts_viscous_frame) v = 0.0;
    }
    for (std::size_t k = 0; k < m.parts_viscous_frame.size() && k < a.parts_viscous_frame.size(); ++k)
      m.parts_viscous_frame[k].second += w * a.parts_viscous_frame[k].second;
    if (m.parts_symmetric.empty()) {
      m.parts_symmetric = a.parts_symmetric;
      for (auto& [name, v] : m.parts_symmetric) v = 0.0;
    }
    for (std::size_t k = 0; k < m.parts_symmetric.size() && k < a.parts_symmetric.size(); ++k)
      m.parts_symmetric[k].second += w * a.parts_symmetric[k].second;
    m.mirrors += a.mirrors, m.guarded += a.guarded;
    m.predicted = m.predicted && a.predicted;
  }
  return m;
}

void add_wall_force_keys(nlohmann::ordered_json& j, const Scene& s, const WallForceTorque& t) {
  const double np_re = power_number(power(s.speed, 1.0), s.density, s.speed, s.swept_diameter()) * s.reynolds;
  // The route: the symmetric form's pressure part (the difference form gives the walls almost no
  // pressure, flow/wall_force.hpp) and the Laplacian's viscous part, moments at the particles.
  const double drive = t.drive_pressure_symmetric + t.drive_viscous;
  j["np_re_wall_force"] = drive * np_re;
  j["torque_wall_force"] = drive;
  j["torque_wall_force_pressure"] = t.drive_pressure_symmetric;
  j["torque_wall_force_viscous"] = t.drive_viscous;
  j["tank_wall_force"] = t.tank_pressure_symmetric + t.tank_viscous;
  j["tank_wall_force_pressure"] = t.tank_pressure_symmetric;
  j["tank_wall_force_viscous"] = t.tank_viscous;
  // drive - tank + these + gravity's = residue (the particles' momentum defect at the fixed point).
  j["wall_force_liquid_moments"] = {{"pressure_pairs", t.liquid_symmetric}, {"pressure_self", t.self_symmetric},
                                    {"viscous_pairs", t.liquid_viscous}, {"gravity", t.gravity}};
  j["wall_force_residue"] = t.residue;
  for (std::size_t k = 0; k < t.parts.size(); ++k)
    j["wall_force_parts"][t.parts[k].first] = {{"pressure", t.parts_symmetric[k].second},
                                               {"viscous", t.parts[k].second.second},
                                               {"pressure_difference", t.parts[k].second.first},
                                               {"viscous_frame", t.parts_viscous_frame[k].second}};
  // The step's difference form as it stands (flow/wall_force.hpp): its pressure part and balance.
  j["wall_force_difference"] = {{"np_re", t.drive * np_re},
                                {"torque", t.drive},
                                {"pressure", t.drive_pressure},
                                {"tank", t.tank},
                                {"tank_pressure", t.tank_pressure},
                                {"liquid_moment_pressure", t.liquid_pressure}};
  // The viscous part in the impeller's frame (the rigid rotation's Laplacian terms taken off), and
  // the moments at the wall instead of at the particles: measured, not the route (the log).
  j["wall_force_frame"] = {{"viscous", t.drive_viscous_frame},
                           {"np_re", (t.drive_pressure_symmetric + t.drive_viscous_frame) * np_re}};
  j["wall_force_at_wall"] = {{"pressure", t.drive_pressure_at_wall},
                             {"viscous", t.drive_viscous_at_wall},
                             {"viscous_frame", t.drive_viscous_frame_at_wall},
                             {"np_re", (t.drive_pressure_at_wall + t.drive_viscous_at_wall) * np_re},
                             {"np_re_frame", (t.drive_pressure_at_wall + t.drive_viscous_frame_at_wall) * np_re}};
  j["wall_force_drive_per_pressure_level"] = t.drive_per_pressure_level;  // N m per Pa of a constant level
  j["wall_force_velocity"] = t.predicted ? "predicted" : "projected";
  j["wall_force_guarded_rows"] = t.guarded;
}

}  // namespace pamg::mps::tank
