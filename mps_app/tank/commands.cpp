#include "tank/commands.hpp"

#include <omp.h>

#include <cstdio>
#include <memory>

#include "common/checkpoint_file.hpp"
#include "common/checkpoint_options.hpp"
#include "tank/balance.hpp"
#include "tank/checkpoint.hpp"
#include "pamg/error.hpp"
#include "tank/quasi_static.hpp"
#include "tank/run.hpp"

namespace pamg::mps::tank {

namespace {
struct Options {
  std::string scene;
  int particles = 0;
  double revolutions = 0.0;
  std::string out = "tank_out";
  int threads = 0;
  bool quiet = false;
  bool no_plot = false;
  int checkpoint_every = 0;
  std::string resume;
  std::vector<long> dump_steps;
  std::string balance;
  bool quasi_static = false;
};

// 0 done (steady or the scene's revolutions), 128 + signal for a clean stop on SIGINT/SIGTERM.
int run_command(const Options& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  std::unique_ptr<TankCheckpoints> ck;
  if (!o.resume.empty()) {
    ck = TankCheckpoints::resume(o.resume, o.checkpoint_every, true);
  } else {
    SceneRecipe r{o.scene.empty() ? "" : read_text_file(o.scene), o.scene, o.particles, o.revolutions};
    ck = std::make_unique<TankCheckpoints>(std::move(r), o.out, o.checkpoint_every, true);
  }
  RunOptions ro{ck->out(), !o.quiet, !o.no_plot, ck.get()};
  ro.dump_steps = o.dump_steps;
  Scene scene = make_scene(ck->recipe());
  if (o.quasi_static) scene.mode = "quasi_static";
  if (scene.quasi_static() && (o.checkpoint_every > 0 || !o.resume.empty()))
    throw Error("tank: the quasi-static evaluation takes no checkpoints (--checkpoint-every, --resume)");
  if (scene.quasi_static()) {
    // Its own clean stop (tank/quasi_static.hpp): the summary of the steps done, no checkpoint.
    ro.checkpoints = nullptr;
    ro.stop_on_signals = true;
    const int sig = run_quasi_static(scene, ro);
    return sig ? 128 + sig : 0;
  }
  run(scene, ro);
  return ck->signal() ? 128 + ck->signal() : 0;
}

// --torque-balance: the torques of a finished run, nothing run.
void balance_command(const Options& o) {
  Scene s = o.scene.empty() ? Scene{} : load_scene(o.scene);
  if (o.particles > 0) s.particles = o.particles;
  if (o.revolutions > 0.0) s.revolutions = o.revolutions;
  if (o.threads > 0) omp_set_num_threads(o.threads);
  s.validate();  // the command line can push a value out of range too
  const auto b = torque_balance(s, o.balance);
  std::printf("after %.4g revolutions: drive torque on the impeller %.5g N m, liquid's torque on the tank %.5g N m "
              "(pressure %.4g, viscous %.4g): tank / impeller %.3f\n", b.revolutions, b.impeller_drive,
              b.on_tank.total, b.on_tank.pressure, b.on_tank.viscous, b.on_tank.total / b.impeller_drive);
  for (const auto& c : b.control)
    std::printf("through the cylinder r = %.4g m (%ld particles): %.5g N m (%.5g through it, %.5g on the bottom and lid "
                "inside)\n", c.radius, c.shell_particles, c.drive, c.through, c.walls);
  for (const auto& [name, t] : b.parts)
    std::printf("on the %s: %.5g N m (pressure %.4g, viscous %.4g)\n", name.c_str(), t.total, t.pressure, t.viscous);
  std::printf("the baffles' pressure torque from the nearest particle in front of each face point: %.5g N m\n",
              b.baffles_nearest_pressure);
}
}  // namespace

void add_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "tank",
      "3D stirred tank: a six-blade Rushton turbine in a baffled tank at Re = 1 (mirror walls on\n"
      "convex polygons, implicit viscosity and pressure projection through the library) until the\n"
      "torque is steady; torque, power and Np = P / (rho N^3 D^5) against Np Re = Kp ~ 70.\n"
      "Writes torque.csv, summary.json, VTU frames and charts under --out.\n"
      "SIGINT/SIGTERM stop after the current step with a checkpoint (exit status 128 + signal);\n"
      "--resume DIR continues a stopped or killed run from DIR/checkpoint.bin. --quasi-static: the\n"
      "signal ends it after the current step with summary.json (stop_reason \"interrupted: ...\"), no\n"
      "checkpoint, the same exit status.");
  auto* scene_opt = sub->add_option("--scene", o->scene, "TOML scene file (default: the built-in defaults, as in scenes/tank.toml)")
      ->check(CLI::ExistingFile);
  auto* particles_opt = sub->add_option("--particles", o->particles, "Liquid particles (about; sets l0)")
      ->check(CLI::Range(1000, 50'000'000));
  auto* revolutions_opt = sub->add_option("--revolutions", o->revolutions, "At most this many revolutions (stops earlier when steady)")
      ->check(CLI::PositiveNumber);
  auto* out_opt = sub->add_option("--out", o->out, "Output directory")->capture_default_str();
  sub->add_option("--threads", o->threads, "OpenMP threads (default: OMP_NUM_THREADS)")->check(CLI::PositiveNumber);
  sub->add_flag("-q,--quiet", o->quiet, "No progress output");
  sub->add_flag("--no-plot", o->no_plot, "Do not draw the charts");
  add_checkpoint_options(sub, o->checkpoint_every, o->resume, "steps", "torque.csv is appended to",
                         {scene_opt, particles_opt, revolutions_opt, out_opt});
  sub->add_option("--dump-systems", o->dump_steps,
                  "Write these steps' linear systems (viscous x, y, z and pressure; matrix and right-hand side) as "
                  "Matrix Market under OUT/systems/, for scripts/tank_compare_solvers.py")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--quasi-static", o->quasi_static,
                "Frozen-rotor Stokes evaluation (solver.mode = \"quasi_static\"): the impeller held at "
                "quasi_static.angles angles over one blade-baffle period, the incremental projection marched in "
                "pseudo-time to the steady Stokes flow at each, Np Re as the mean (the creeping-flow limit)");
  auto* balance_opt = sub->add_option("--torque-balance", o->balance,
                  "Do not run: measure the torque on the impeller and on the tank (walls, baffles) of the finished "
                  "run in this directory (its liquid_final.csv; the same --scene), write torque_balance.json there")
      ->check(CLI::ExistingDirectory);
  balance_opt->excludes("--resume")->excludes("--checkpoint-every");
  sub->callback([o] {
    if (!o->balance.empty()) return balance_command(*o);
    const int rc = run_command(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace pamg::mps::tank
