#include "tank/balance.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pamg/error.hpp"
#include "pamg/particles/output.hpp"
#include "tank/discrete_wall_force.hpp"
#include "tank/impeller_parts.hpp"
#include "tank/run.hpp"

namespace pamg::mps::tank {

Torque tank_torque(const Scene& s, const TankState& st) {
  return tank_torque(st, torque_options(s, st));
}

Torque tank_torque(const TankState& st, const TorqueOptions& o) {
  const TankGeometry& g = st.geometry;
  std::vector<index_t> tank;
  for (index_t q = 0; q < g.walls.size(); ++q)
    if (g.walls.body_of_polygon(q) == 0) tank.push_back(q);
  return wall_torque(g.walls, tank, st.position, st.velocity, st.pressure, o);
}

std::vector<std::pair<std::string, Torque>> tank_torque_parts(const Scene& s, const TankState& st) {
  const TorqueOptions o = torque_options(s, st);
  const TankGeometry& g = st.geometry;
  std::vector<index_t> side, bottom, lid, baffles;
  for (const auto& part : g.parts)
    for (index_t q = part.first; q < part.last; ++q) {
      if (part.name.rfind("baffle", 0) == 0) baffles.push_back(q);
      else if (part.name != "tank") continue;
      else if (q == g.top_polygon) lid.push_back(q);
      else if (g.walls.normal(q)[2] > 0.5) bottom.push_back(q);
      else side.push_back(q);
    }
  std::vector<std::pair<std::string, Torque>> r;
  for (const auto& [name, list] : {std::pair{"side wall", &side}, {"bottom", &bottom}, {"lid", &lid}, {"baffles", &baffles}})
    r.emplace_back(name, wall_torque(g.walls, *list, st.position, st.velocity, st.pressure, o));
  return r;
}

double baffles_nearest_pressure_torque(const Scene& /*s*/, const TankState& st) {
  const TankGeometry& g = st.geometry;
  const double h = 0.5 * st.spacing, reach = 1.5 * st.spacing;
  double torque = 0.0;
  for (const auto& part : g.parts) {
    if (part.name.rfind("baffle", 0) != 0) continue;
    for (index_t q = part.first; q < part.last; ++q) {
      if (g.walls.polygon(q).size() != 4) throw Error("tank: a baffle face is not a quadrilateral");
      const pp::Vec<3> n = g.walls.normal(q), v0 = g.walls.vertex(q, 0), v1 = g.walls.vertex(q, 1),
                       v2 = g.walls.vertex(q, 2), v3 = g.walls.vertex(q, 3);
      // A bilinear grid of about l0/2 over the (planar, convex) face; each point's area its share.
      const int ns = std::max(1, static_cast<int>(std::ceil((v1 - v0).norm() / h)));
      const int nt = std::max(1, static_cast<int>(std::ceil((v3 - v0).norm() / h)));
      const double area = 0.5 * ((v2 - v0).cross(v3 - v1)).norm(), da = area / (ns * nt);
      for (int a = 0; a < ns; ++a)
        for (int b = 0; b < nt; ++b) {
          const double u = (a + 0.5) / ns, w = (b + 0.5) / nt;
          const pp::Vec<3> xw = (1 - u) * (1 - w) * v0 + u * (1 - w) * v1 + u * w * v2 + (1 - u) * w * v3;
          double best = reach * reach, p = 0.0;
          bool found = false;
          for (std::size_t i = 0; i < st.position.size(); ++i) {
            const pp::Vec<3> d = st.position[i] - xw;
            if (d.dot(n) <= 0.0) continue;
            const double d2 = d.squaredNorm();
            if (d2 < best) best = d2, p = st.pressure[i], found = true;
          }
          if (found) torque += xw.cross(-p * n * da)[2];
        }
    }
  }
  return torque;
}

TorqueBalance torque_balance(const Scene& s, const std::string& dir) {
  std::ifstream sf(dir + "/summary.json");
  if (!sf) throw Error("tank: cannot read '" + dir + "/summary.json'");
  const auto j = nlohmann::json::parse(sf);
  TankState st;
  prepare(s, st);
  TorqueBalance b;
  b.revolutions = j.at("revolutions").get<double>();
  st.geometry.advance(b.revolutions / s.speed);
  auto liquid = pp::read_csv<3>(dir + "/liquid_final.csv");
  st.position = std::move(liquid.set.position);
  st.velocity = std::move(liquid.set.velocity);
  st.pressure = std::move(liquid.set.pressure);
  // A quasi-static run's liquid_final.csv is its last angle's fill, whose count differs from the
  // first angle's (summary "particles") by a few.
  const auto& angles = j.contains("angles") ? j["angles"] : nlohmann::json();
  const long long expected = !angles.empty() && angles.back().contains("particles")
                                 ? angles.back()["particles"].get<long long>()
                                 : j.at("particles").get<long long>();
  if (static_cast<long long>(st.position.size()) != expected)
    throw Error("tank: '" + dir + "/liquid_final.csv' does not hold the run's particles");
  b.impeller_drive = impeller_torque(s, st).drive;
  b.on_tank = tank_torque(s, st);
  for (double R : control_radii(s)) b.control.push_back(control_torque(s, st, R));
  b.parts = tank_torque_parts(s, st);
  b.baffles_nearest_pressure = baffles_nearest_pressure_torque(s, st);
  nlohmann::ordered_json out = {{"revolutions", b.revolutions},
                                      {"control_radius", {b.control[0].radius, b.control[1].radius}},
                                      {"control_torque", {b.control[0].drive, b.control[1].drive}},
                                      {"impeller_drive", b.impeller_drive},
                                      {"tank", b.on_tank.total},
                                      {"tank_pressure", b.on_tank.pressure},
                                      {"tank_viscous", b.on_tank.viscous},
                                      {"tank_area", b.on_tank.area},
                                      {"tank_skipped_area", b.on_tank.skipped_area}};
  for (const auto& [name, t] : b.parts)
    out["tank_parts"][name] = {{"total", t.total}, {"pressure", t.pressure}, {"viscous", t.viscous},
                               {"area", t.area}, {"skipped_area", t.skipped_area}};
  out["baffles_nearest_pressure"] = b.baffles_nearest_pressure;
  // The impeller's drive torque from the wall stresses by part, with each reading of the wall
  // pressure (issue 10: which part, and whether the fit or the field, is off), and Np Re per N m.
  out["np_re_per_drive_torque"] =
      power_number(power(s.speed, 1.0), s.density, s.speed, s.swept_diameter()) * s.reynolds;
  for (const auto& [fit, how] : {std::pair{"quadratic", flow::PressureFit::quadratic},
                                 {"linear", flow::PressureFit::linear},
                                 {"nearest", flow::PressureFit::nearest}}) {
    TorqueOptions o = torque_options(s, st);
    o.pressure_fit = how;
    const Torque on_tank = tank_torque(st, o);
    out["tank_by_fit"][fit] = {{"pressure", on_tank.pressure}, {"viscous", on_tank.viscous}};
    for (const auto& [name, t] : impeller_torque_parts(st, o))
      out["impeller_drive_parts"][fit][name] = {{"pressure", -t.pressure},
                                                {"viscous", -t.viscous},
                                                {"area", t.area},
                                                {"skipped_area", t.skipped_area},
                                                {"dry_area", t.dry_area}};
  }
  // The discrete momentum equation's wall torque (tank/discrete_wall_force.hpp), with the step's
  // parameters (the frozen run's when it was one) and its u* when the run saved it.
  std::vector<pp::Vec<3>> predicted;
  if (std::filesystem::exists(dir + "/liquid_final_predicted.csv")) {
    predicted = pp::read_csv<3>(dir + "/liquid_final_predicted.csv").set.velocity;
    if (predicted.size() != st.position.size())
      throw Error("tank: '" + dir + "/liquid_final_predicted.csv' does not hold the run's particles");
  }
  const bool frozen = j.contains("mode") && j["mode"] == "quasi_static";
  const auto fp = frozen ? frozen_flow_params(s, st) : flow_params(s, st);
  add_wall_force_keys(out, s, wall_force_torque(st, fp, predicted));
  std::ofstream(dir + "/torque_balance.json") << out.dump(2) << "\n";
  return b;
}

}  // namespace pamg::mps::tank
