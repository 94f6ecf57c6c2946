#include "hybrid/run.hpp"

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hybrid/particle_solver.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::hybrid {

namespace {
// The bin sweep (and for the hybrid the unbinned measure) into the details.
void sweep_details(const OutletSamples& smp, double w, int batches, bool points, CaseResult& r) {
  for (const auto& b : bin_sweep(smp, 0.0, w, kSweepBins, batches)) {
    const std::string k = "mixing_index_bins_" + std::to_string(b.bins);
    r.details.emplace_back(k, b.measures.mixing_index);
    r.details.emplace_back(k + "_error", b.measures.mixing_index_error);
    r.details.emplace_back("noise_floor_bins_" + std::to_string(b.bins), b.measures.noise_floor);
  }
  if (!points) return;
  const auto m = measure_points(smp, batches);
  r.details.emplace_back("mixing_index_points", m.mixing_index);
  r.details.emplace_back("mixing_index_points_error", m.mixing_index_error);
}

void cell_field(const ChannelGrid& g, const std::vector<double>& c, CaseResult& r) {
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) {
      const double v = c[static_cast<std::size_t>(j) * g.nx() + i];
      if (g.fluid(i, j) && std::isfinite(v))
        r.field.push_back({(i + 0.5) * g.h(), (j + 0.5) * g.h(), v});
    }
}
}  // namespace

CaseResult run_case(const Scene& s, Method m, const FlowField& flow, bool progress,
                    HybridCheckpoints* ck) {
  const auto& g = *flow.grid;
  const double w = g.params().width;
  CaseResult r;
  const std::clock_t cpu0 = std::clock();
  r.method = m;
  r.pe = s.peclet;
  if (m == Method::fvm || m == Method::fvm2) {
    FvmParams p;
    p.peclet = s.peclet;
    p.limiter = m == Method::fvm ? Limiter::none : s.limiter;
    p.solver = s.concentration_solver;
    const auto res = solve_fvm_concentration(flow, p);
    r.outlet = rebin_profile(res.outlet, g.h(), 0.0, w, s.outlet_bins);
    r.measures = measure_profile(r.outlet);
    r.seconds = res.seconds;
    r.particles_or_cells = g.fluid_cells();
    r.details = {{"linear_solves", res.solves.solves},
                 {"linear_iterations", static_cast<double>(res.solves.iterations)},
                 {"corrections", res.corrections},
                 {"correction_error_estimate", res.error_estimate}};
    cell_field(g, res.c, r);
  } else if (m == Method::mc) {
    RandomWalkParams p = s.mc;
    p.peclet = s.peclet;
    p.bins = s.outlet_bins;
    const auto res = run_random_walk(flow, p, ck);
    r.outlet = res.outlet;
    r.measures = res.measures;
    r.seconds = res.seconds;
    r.particles_or_cells = p.walkers;
    r.details = {{"steps", static_cast<double>(res.steps)},
                 {"lost_walkers", static_cast<double>(res.lost)},
                 {"dt", res.dt}};
    cell_field(g, res.field, r);
    sweep_details(res.samples, w, p.batches, false, r);
    r.samples = res.samples;
  } else {
    HybridRunParams p;
    p.hybrid = s.hybrid;
    p.peclet = s.peclet;
    p.bins = s.outlet_bins;
    p.progress = progress;
    const auto res = run_hybrid(flow, p, ck);
    r.outlet = res.outlet;
    r.measures = res.measures;
    r.seconds = res.seconds;
    r.particles_or_cells = res.mean_particles;
    r.details = {{"steps", res.steps},
                 {"dt", res.dt},
                 {"l0", res.l0},
                 {"l_min", res.l_min},
                 {"lanes", static_cast<double>(res.lanes)},
                 {"implicit", res.implicit ? 1.0 : 0.0},
                 {"diffusion_number", res.diffusion_number},
                 {"linear_solves", res.solves.solves},
                 {"linear_iterations", static_cast<double>(res.solves.iterations)},
                 {"lsmps_fallbacks", static_cast<double>(res.fallbacks)},
                 {"wall_corrections", static_cast<double>(res.wall_corrections)},
                 {"shift_beta", res.shift_beta},
                 {"shift_rms", res.shift_rms},
                 {"shift_to_diffusion", res.shift_to_diffusion},
                 {"mixing_index_crossings", res.crossings.mixing_index},
                 {"mixing_index_crossings_error", res.crossings.mixing_index_error},
                 {"mean_crossings", res.crossings.mean},
                 {"mixing_index_slab_grid_flux", res.slab_grid_flux.mixing_index},
                 {"particle_steps", res.particle_steps},
                 {"cost_start_seconds", res.phases.start},
                 {"cost_advect_seconds", res.phases.advect},
                 {"cost_bookkeeping_seconds", res.phases.bookkeeping},
                 {"cost_neighbours_seconds", res.phases.neighbours},
                 {"cost_diffusion_seconds", res.phases.diffusion},
                 {"cost_shift_seconds", res.phases.shift},
                 {"cost_sampling_seconds", res.phases.sampling}};
    r.field = res.field;
    sweep_details(res.slab, w, p.hybrid.batches, true, r);
    r.samples = res.slab;
  }
  r.cpu_seconds = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  return r;
}

void write_case(const std::string& dir, const Scene& s, const FlowField& flow, const CaseResult& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("hybrid: cannot create " + dir + ": " + ec.message());
  const auto& g = *flow.grid;
  const auto& fr = flow.report;
  nlohmann::json j;
  j["pe"] = r.pe;
  j["method"] = to_string(r.method);
  j["mixing_index"] = r.measures.mixing_index;
  j["mixing_index_error"] = r.measures.mixing_index_error;
  j["segregation"] = r.measures.segregation;
  j["mean"] = r.measures.mean;
  j["noise_floor"] = r.measures.noise_floor;
  j["samples"] = r.measures.samples;
  j["seconds"] = r.seconds;
  j["cpu_seconds"] = r.cpu_seconds;
  j["particles_or_cells"] = r.particles_or_cells;
  j["outlet_bins"] = s.outlet_bins;
  j["grid_resolution"] = s.resolution;
  j["particles_per_width"] = s.hybrid.particles_per_width;
  j["limiter"] = r.method == Method::fvm2 ? to_string(s.limiter) : (r.method == Method::fvm ? "none (upwind)" : "");
  for (const auto& [k, v] : r.details) j["details"][k] = v;
  auto stats = [](const SystemStats& st) {
    return nlohmann::json{{"solves", st.solves}, {"iterations", st.iterations},
                          {"max_iterations", st.max_iterations}, {"seconds", st.seconds}};
  };
  j["flow"] = {{"reynolds", s.flow.reynolds}, {"solver", s.flow.solver},
               {"cells", g.fluid_cells()}, {"outer_iterations", fr.outer_iterations},
               {"max_imbalance", fr.max_imbalance}, {"seconds", fr.seconds},
               {"momentum_u", stats(fr.momentum_u)}, {"momentum_v", stats(fr.momentum_v)},
               {"pressure", stats(fr.pressure)}};
  {
    std::ofstream f(dir + "/summary.json");
    if (!f) throw Error("hybrid: cannot write " + dir + "/summary.json");
    f << j.dump(2) << '\n';
  }
  write_profile_csv(dir + "/outlet_profile.csv", r.outlet);
  std::ofstream f(dir + "/field.csv");
  if (!f) throw Error("hybrid: cannot write " + dir + "/field.csv");
  f << "x,y,c\n";
  f.precision(7);
  for (const auto& p : r.field) f << p[0] << ',' << p[1] << ',' << p[2] << '\n';
  if (!f) throw Error("hybrid: writing " + dir + "/field.csv failed");
}

}  // namespace pamg::mps::hybrid
