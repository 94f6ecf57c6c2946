#include "hybrid/scene.hpp"

#include <cmath>
#include <sstream>

#include "common/toml_scene.hpp"
#include "pamg/backend.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::hybrid {

std::string to_string(Method m) {
  switch (m) {
    case Method::hybrid: return "hybrid";
    case Method::fvm: return "fvm";
    case Method::fvm2: return "fvm2";
    case Method::mc: return "mc";
  }
  return "?";
}

Method parse_method(const std::string& s) {
  for (Method m : {Method::hybrid, Method::fvm, Method::fvm2, Method::mc})
    if (s == to_string(m)) return m;
  throw Error("hybrid: method '" + s + "' is not one of hybrid, fvm, fvm2, mc");
}

namespace {
template <class T>
void require(bool ok, const char* name, T value, const char* rule) {
  if (ok) return;
  std::ostringstream m;
  m << "hybrid: " << name << " = " << value << " is out of range (" << rule << ")";
  throw Error(m.str());
}

void known_backend(const std::string& name) {
  for (const auto& n : backend_names())
    if (n == name) return;
  (void)make_backend(name);  // throws naming the known backends
}
}  // namespace

void Scene::validate() const {
  channel.validate();
  require(resolution >= 2 && resolution <= 1024, "grid.resolution", resolution, "2 to 1024");
  require(flow.reynolds > 0 && flow.reynolds <= 1e3, "flow.reynolds", flow.reynolds, "(0, 1000]");
  require(flow.tolerance > 0 && flow.tolerance < 1, "flow.tolerance", flow.tolerance, "(0, 1)");
  require(flow.relax_velocity > 0 && flow.relax_velocity < 1, "flow.relax_velocity",
          flow.relax_velocity, "(0, 1)");
  require(flow.max_outer >= 1, "flow.max_outer", flow.max_outer, ">= 1");
  require(peclet > 0 && peclet <= 1e9, "concentration.peclet", peclet, "(0, 1e9]");
  require(outlet_bins >= 2 && outlet_bins <= 100000, "concentration.outlet_bins", outlet_bins, "2 to 1e5");
  require(mc.walkers >= 100 && mc.walkers <= 1'000'000'000LL, "mc.walkers", mc.walkers, "100 to 1e9");
  require(mc.courant > 0 && mc.courant <= 0.5, "mc.courant", mc.courant, "(0, 0.5]");
  require(mc.batches >= 2 && mc.batches <= 1000, "mc.batches", mc.batches, "2 to 1000");
  require(hybrid.particles_per_width >= 4 && hybrid.particles_per_width <= 2000,
          "hybrid.particles_per_width", hybrid.particles_per_width, "4 to 2000");
  require(hybrid.fine_particles_per_width == 0 ||
              (hybrid.fine_particles_per_width >= hybrid.particles_per_width &&
               hybrid.fine_particles_per_width <= 20000),
          "hybrid.fine_particles_per_width", hybrid.fine_particles_per_width,
          "0 (uniform) or particles_per_width to 20000");
  require(hybrid.fine_band > 0 && hybrid.fine_band <= 100, "hybrid.fine_band", hybrid.fine_band, "(0, 100]");
  require(hybrid.grading > 1 && hybrid.grading <= 2, "hybrid.grading", hybrid.grading, "(1, 2]");
  require(hybrid.courant > 0 && hybrid.courant <= 4, "hybrid.courant", hybrid.courant, "(0, 4] (in max(l0, h))");
  require(hybrid.re >= 2.5 && hybrid.re <= 5, "hybrid.re", hybrid.re, "[2.5, 5] l0");
  require(hybrid.shift_beta >= 0 && hybrid.shift_beta <= 0.2, "hybrid.shift_beta", hybrid.shift_beta, "[0, 0.2]");
  require(hybrid.implicit_threshold > 0, "hybrid.implicit_threshold", hybrid.implicit_threshold, "> 0");
  require(hybrid.flow_throughs >= 0.5 && hybrid.flow_throughs <= 100, "hybrid.flow_throughs",
          hybrid.flow_throughs, "[0.5, 100]");
  require(hybrid.sample_throughs > 0 && hybrid.sample_throughs <= 100, "hybrid.sample_throughs",
          hybrid.sample_throughs, "(0, 100]");
  require(hybrid.batches >= 2 && hybrid.batches <= 1000, "hybrid.batches", hybrid.batches, "2 to 1000");
  require(hybrid.tolerance > 0 && hybrid.tolerance < 1, "hybrid.tolerance", hybrid.tolerance, "(0, 1)");
  require(hybrid.shift_across >= 0.0 && hybrid.shift_across <= 1.0, "hybrid.shift_across",
          hybrid.shift_across, "0 to 1");
  require(hybrid.shift_across_far == -1.0 || (hybrid.shift_across_far >= 0.0 && hybrid.shift_across_far <= 1.0),
          "hybrid.shift_across_far", hybrid.shift_across_far, "0 to 1, or -1 (off)");
  require(hybrid.velocity_table >= 0 && hybrid.velocity_table <= 16, "hybrid.velocity_table",
          hybrid.velocity_table, "0 to 16");
  known_backend(flow.solver);
  known_backend(concentration_solver);
  known_backend(hybrid.solver);
  (void)ChannelGrid(channel, resolution);  // lengths must be whole numbers of cells
}

namespace {
Scene from_toml(TomlScene& t) {
  Scene s;
  auto& c = s.channel;
  t.read("channel", "width", c.width);
  t.read("channel", "angle", c.angle);
  t.read("channel", "amplitude", c.amplitude);
  t.read("channel", "pitch", c.pitch);
  t.read("channel", "periods", c.periods);
  t.read("channel", "inlet_length", c.inlet_length);
  t.read("channel", "outlet_length", c.outlet_length);
  t.read("grid", "resolution", s.resolution);
  t.read("flow", "reynolds", s.flow.reynolds);
  std::string inlet = to_string(s.flow.inlet);
  t.read("flow", "inlet", inlet);
  s.flow.inlet = parse_inlet_profile(inlet, "flow.inlet");
  t.read("flow", "solver", s.flow.solver);
  t.read("flow", "tolerance", s.flow.tolerance);
  t.read("flow", "relax_velocity", s.flow.relax_velocity);
  t.read("flow", "max_outer", s.flow.max_outer);
  t.read("concentration", "peclet", s.peclet);
  std::string lim = to_string(s.limiter);
  t.read("concentration", "limiter", lim);
  s.limiter = parse_limiter(lim, "concentration.limiter");
  t.read("concentration", "solver", s.concentration_solver);
  t.read("concentration", "outlet_bins", s.outlet_bins);
  double walkers = static_cast<double>(s.mc.walkers);
  t.read("mc", "walkers", walkers);
  s.mc.walkers = std::llround(walkers);
  t.read("mc", "courant", s.mc.courant);
  t.read("mc", "batches", s.mc.batches);
  int seed = static_cast<int>(s.mc.seed);
  t.read("mc", "seed", seed);
  s.mc.seed = static_cast<std::uint64_t>(seed);
  auto& hy = s.hybrid;
  t.read("hybrid", "particles_per_width", hy.particles_per_width);
  t.read("hybrid", "fine_particles_per_width", hy.fine_particles_per_width);
  t.read("hybrid", "fine_band", hy.fine_band);
  t.read("hybrid", "grading", hy.grading);
  t.read("hybrid", "shift_uniform_only", hy.shift_uniform_only);
  t.read("hybrid", "shift_along_flow", hy.shift_along_flow);
  t.read("hybrid", "shift_across", hy.shift_across);
  t.read("hybrid", "shift_across_far", hy.shift_across_far);
  t.read("hybrid", "lane_start", hy.lane_start);
  t.read("hybrid", "courant", hy.courant);
  t.read("hybrid", "re", hy.re);
  t.read("hybrid", "shift_beta", hy.shift_beta);
  t.read("hybrid", "implicit_threshold", hy.implicit_threshold);
  t.read("hybrid", "flow_throughs", hy.flow_throughs);
  t.read("hybrid", "sample_throughs", hy.sample_throughs);
  t.read("hybrid", "batches", hy.batches);
  t.read("hybrid", "solver", hy.solver);
  t.read("hybrid", "tolerance", hy.tolerance);
  t.read("hybrid", "velocity_table", hy.velocity_table);
  t.finish();
  s.validate();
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

}  // namespace pamg::mps::hybrid
