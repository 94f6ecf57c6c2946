#include "hybrid/commands.hpp"

#include <omp.h>

#include <cstdio>
#include <memory>

#include "common/checkpoint_file.hpp"
#include "common/checkpoint_options.hpp"
#include "hybrid/checkpoint.hpp"
#include "hybrid/run.hpp"

namespace pamg::mps::hybrid {

namespace {
struct Options {
  double pe = 0.0;
  std::string method = "hybrid";
  std::string scene;
  int resolution = 0;
  int particles_per_width = 0;
  long long walkers = 0;
  std::string out = "hybrid_out";
  int threads = 0;
  bool quiet = false;
  int checkpoint_every = 0;
  std::string resume;
  bool samples = false;
};

// 0 done, 128 + signal for a clean stop on SIGINT/SIGTERM (hybrid and mc only).
int run_command(const Options& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  std::unique_ptr<HybridCheckpoints> ck;
  SceneRecipe recipe{o.scene.empty() ? "" : read_text_file(o.scene), o.scene, o.method, o.pe,
                     o.resolution, o.particles_per_width, o.walkers};
  const std::string out = o.resume.empty() ? o.out : o.resume;
  if (!o.resume.empty()) {
    ck = HybridCheckpoints::resume(o.resume, o.checkpoint_every, true);
    recipe = ck->recipe();
  } else if (const Method m = parse_method(o.method); m == Method::hybrid || m == Method::mc ||
                                                      o.checkpoint_every > 0) {
    ck = std::make_unique<HybridCheckpoints>(recipe, out, o.checkpoint_every, true);  // refuses fvm
  }
  const Scene s = make_scene(recipe);
  const Method m = parse_method(recipe.method);
  const ChannelGrid grid(s.channel, s.resolution);
  if (!o.quiet)
    std::fprintf(stderr, "hybrid: flow on %d fluid cells (%d per width), Re = %g%s\n",
                 grid.fluid_cells(), s.resolution, s.flow.reynolds,
                 ck && ck->resuming() ? " (stored in the checkpoint)" : "");
  const FlowField flow = ck && ck->resuming() ? ck->stored_flow(grid) : solve_flow(grid, s.flow, !o.quiet);
  const auto& fr = flow.report;
  if (!o.quiet)
    std::fprintf(stderr,
                 "hybrid: SIMPLEC %d iterations, %.2f s; iterations u %lld, v %lld, p' %lld; "
                 "max cell imbalance %.1e\n",
                 fr.outer_iterations, fr.seconds, fr.momentum_u.iterations,
                 fr.momentum_v.iterations, fr.pressure.iterations, fr.max_imbalance);
  if (ck) ck->set_flow(flow);
  CaseResult r;
  try {
    r = run_case(s, m, flow, !o.quiet, ck.get());
  } catch (const StoppedBySignal& stop) {
    ck->write_stopped_summary(stop.signal);
    std::printf("%s stopped by %s; wrote %s/checkpoint.bin and %s/summary.json\n",
                to_string(m).c_str(), StopSignals::name(stop.signal), out.c_str(), out.c_str());
    return 128 + stop.signal;
  }
  if (ck) r.seconds += ck->seconds_before();
  write_case(out, s, flow, r);
  if (o.samples) write_samples_binary(out + "/outlet_samples.bin", r.samples);
  if (ck) ck->annotate_summary();
  std::printf("%s Pe = %g: M = %.5f +- %.5f, I = %.5f, %.2f s, %lld %s; wrote %s/summary.json\n",
              to_string(m).c_str(), r.pe, r.measures.mixing_index, r.measures.mixing_index_error,
              r.measures.segregation, r.seconds, r.particles_or_cells,
              m == Method::mc ? "walkers" : m == Method::hybrid ? "particles" : "cells",
              out.c_str());
  return 0;
}
}  // namespace

void add_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "hybrid",
      "Mixing of two streams in a serpentine channel at Re = 1: the steady flow by finite volumes\n"
      "(SIMPLEC), the concentration by the hybrid particle method, upwind (fvm) or TVD (fvm2)\n"
      "finite volumes, or a Monte Carlo random walk (mc). Writes summary.json,\n"
      "outlet_profile.csv and field.csv. hybrid and mc march (time steps, walkers): SIGINT/SIGTERM\n"
      "stop them with a checkpoint (exit status 128 + signal) and --resume DIR continues; fvm and\n"
      "fvm2 are steady solves without checkpoints.");
  auto* pe_opt = sub->add_option("--pe", o->pe, "Peclet number U w / D (default: the scene's, 1e4)")
      ->check(CLI::PositiveNumber);
  auto* method_opt = sub->add_option("--method", o->method, "hybrid, fvm, fvm2 or mc")->capture_default_str();
  auto* scene_opt = sub->add_option("--scene", o->scene, "TOML scene file (default: as scenes/hybrid.toml)")
      ->check(CLI::ExistingFile);
  auto* resolution_opt = sub->add_option("--resolution", o->resolution, "Grid cells per channel width (flow and fvm)")
      ->check(CLI::Range(2, 1024));
  auto* ppw_opt = sub->add_option("--particles-per-width", o->particles_per_width,
                  "Hybrid particle spacing l0 = w / N")->check(CLI::Range(4, 2000));
  auto* walkers_opt = sub->add_option("--walkers", o->walkers, "Monte Carlo walkers")->check(CLI::Range(100LL, 1000000000LL));
  auto* out_opt = sub->add_option("--out", o->out, "Output directory")->capture_default_str();
  sub->add_option("--threads", o->threads, "OpenMP threads (default: OMP_NUM_THREADS)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("-q,--quiet", o->quiet, "No progress output");
  sub->add_flag("--samples", o->samples,
                "Also write DIR/outlet_samples.bin, the raw outlet samples (hybrid, mc): n (int64), "
                "y, c, w (n doubles each), batch (n int32)");
  add_checkpoint_options(sub, o->checkpoint_every, o->resume,
                         "steps (hybrid) or K walkers (mc)",
                         "its method and flow too; the CSVs are written at the end",
                         {pe_opt, method_opt, scene_opt, resolution_opt, ppw_opt, walkers_opt, out_opt},
                         ". fvm and fvm2 are steady solves (no time steps): refused");
  sub->callback([o] {
    const int rc = run_command(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace pamg::mps::hybrid
