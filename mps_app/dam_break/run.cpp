#include "dam_break/run.hpp"
#include "dam_break/step_helpers.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "common/checkpoint_file.hpp"
#include "common/resources.hpp"
#include "common/run_script.hpp"
#include "common/stop_signals.hpp"
#include "dam_break/memory.hpp"
#include "dam_break/run_output.hpp"
#include "pamg/error.hpp"
#include "pamg/particles/output.hpp"

namespace pamg::mps::dam_break {

namespace pp = pamg::particles;
using pp::Kind;

using detail::Clock;
using detail::since;

namespace {
constexpr const char* kApplication = "dam-break";

std::string checkpoint_path(const std::string& out) { return out + "/checkpoint.bin"; }

// One run, fresh or resumed: the simulation, the totals, front.csv, the checkpoints.
class Runner {
 public:
  Runner(const Scene& scene, const RunOptions& o) : o_(o), scene_(scene) {}

  void start_fresh() {
    if (o_.check_memory) check_memory_estimate();
    sim_ = std::make_unique<Simulation>(scene_);
    init_result();
    if (!o_.out.empty()) {
      std::filesystem::create_directories(o_.out);
      // A checkpoint left in out by an earlier run is not this run's.
      std::error_code ec;
      std::filesystem::remove(checkpoint_path(o_.out), ec);
      write_file_atomically(o_.out + "/scene.toml", to_toml(scene_));
      front_.open(o_.out + "/front.csv", std::ios::trunc);
      if (!front_) throw Error("cannot write " + o_.out + "/front.csv");
      front_ << "t,T,Z,tau,H\n";
    }
    record();
  }

  void start_resumed(CheckpointReader& c) {
    if (o_.check_memory) check_memory_estimate();
    sim_ = std::make_unique<Simulation>(scene_);
    init_result();
    sim_->load_state(c);
    r_.step_seconds = c.get<double>("step_seconds");
    r_.ppe_seconds = c.get<double>("ppe_seconds");
    r_.search_seconds = c.get<double>("search_seconds");
    r_.assembly_seconds = c.get<double>("assembly_seconds");
    r_.ppe_iterations = c.get<long long>("ppe_iterations");
    r_.max_ppe_iterations = c.get<int>("max_ppe_iterations");
    r_.ppe_unconverged = c.get<long long>("ppe_unconverged");
    r_.ppe_fallbacks = c.get<long long>("ppe_fallbacks");
    r_.retries = c.get<long long>("retries");
    r_.collisions = c.get<long long>("collisions");
    r_.overlaps = c.get<long long>("overlaps");
    r_.dt_min = c.get<double>("dt_min");
    r_.dt_max = c.get<double>("dt_max");
    r_.front = c.get_vector<FrontSample>("front");
    wall_before_ = c.get<double>("wall_seconds");
    const auto front_mark = c.get<FileMark>("front_csv");
    c.finish();
    r_.steps = sim_->steps();
    r_.resumed_from_step = sim_->steps();
    if (r_.front.empty()) throw Error("checkpoint: no front samples");
    // front.csv back to the rows it had at the checkpoint, then appended to.
    const std::string path = o_.out + "/front.csv";
    restore_file(path, front_mark);
    front_.open(path, std::ios::app);
    if (!front_) throw Error("cannot append to " + path);
    if (o_.progress)
      std::printf("dam break: resumed from %s at step %lld (t = %.6g s)\n",
                  checkpoint_path(o_.out).c_str(), sim_->steps(), sim_->time());
  }

  RunResult finish_run();

 private:
  void init_result() {
    r_.solver = scene_.solver;
    r_.threads = omp_get_max_threads();
    r_.fluid = sim_->count(Kind::fluid);
    r_.wall = sim_->count(Kind::wall);
    r_.dummy = sim_->count(Kind::dummy);
    r_.l0 = sim_->spacing();
    r_.dt_min = 1e300;
  }

  void check_memory_estimate() {
    const MemoryEstimate e = estimate_memory(scene_);
    r_.memory_estimate_bytes = e.bytes;
    if (o_.progress && e.bytes > 0)
      std::printf("dam break: expected peak memory %.3f GB (%s)\n", e.bytes / 1e9, e.detail.c_str());
    require_memory(e.bytes, "the dam break with " + std::to_string(e.particles) + " particles (" +
                                e.detail + ")");
  }

  void record() {
    const FrontSample s = sim_->measure();
    r_.front.push_back(s);
    if (front_) front_ << s.t << ',' << s.T << ',' << s.Z << ',' << s.tau << ',' << s.H << '\n';
  }

  void write_checkpoint() {
    if (o_.out.empty()) return;
    front_.flush();
    if (!front_) throw Error("cannot write " + o_.out + "/front.csv");
    CheckpointWriter c(kApplication);
    c.put("scene", to_toml(sim_->scene()));
    sim_->save_state(c);
    c.put("step_seconds", r_.step_seconds);
    c.put("ppe_seconds", r_.ppe_seconds);
    c.put("search_seconds", r_.search_seconds);
    c.put("assembly_seconds", r_.assembly_seconds);
    c.put("ppe_iterations", r_.ppe_iterations);
    c.put("max_ppe_iterations", r_.max_ppe_iterations);
    c.put("ppe_unconverged", r_.ppe_unconverged);
    c.put("ppe_fallbacks", r_.ppe_fallbacks);
    c.put("retries", r_.retries);
    c.put("collisions", r_.collisions);
    c.put("overlaps", r_.overlaps);
    c.put("dt_min", r_.dt_min);
    c.put("dt_max", r_.dt_max);
    c.put("front", r_.front);
    c.put("wall_seconds", wall_before_ + since(t0_));
    c.put("front_csv", mark_file(o_.out + "/front.csv"));
    c.write(checkpoint_path(o_.out));
    // A run resumed from here starts without a PPE hierarchy: this one builds afresh too, so
    // that both continue the same (Scene::reuse carries aggregates only between checkpoints).
    sim_->rebuild_ppe();
  }

  void add(const StepInfo& s) {
    r_.steps = sim_->steps();
    r_.step_seconds += s.seconds;
    r_.ppe_seconds += s.ppe_seconds;
    r_.search_seconds += s.search_seconds;
    r_.assembly_seconds += s.assembly_seconds;
    r_.ppe_iterations += s.ppe_iterations;
    r_.max_ppe_iterations = std::max(r_.max_ppe_iterations, s.ppe_iterations);
    r_.ppe_unconverged += !s.ppe_converged;
    r_.ppe_fallbacks += s.ppe_fallback;
    r_.retries += s.retries > 0;
    r_.collisions += s.collisions;
    r_.dt_min = std::min(r_.dt_min, s.dt);
    r_.dt_max = std::max(r_.dt_max, s.dt);
    if (s.min_distance < 0.1) {
      // Overlapping particles: the collision safeguard could not keep them apart.
      if (r_.overlaps++ < 10)
        std::fprintf(stderr, "step %lld: particles %lld and %lld overlap (distance %.3f l0)\n",
                     sim_->steps(), s.closest_a, s.closest_b, s.min_distance);
    }
    if (!s.ppe_converged)
      std::fprintf(stderr, "step %lld: PPE not converged after %d iterations (residual %.2e)%s\n",
                   sim_->steps(), s.ppe_iterations, s.ppe_residual,
                   s.ppe_fallback ? ", solved by the direct fallback" : ", accepted");
  }

  void loop();
  void print_progress(const StepInfo& s);
  void print_totals() const;

  RunOptions o_;
  Scene scene_;
  std::unique_ptr<Simulation> sim_;
  RunResult r_;
  std::ofstream front_;
  Clock::time_point t0_ = Clock::now();
  double wall_before_ = 0.0;  // of the runs before a resume
  Clock::time_point last_print_ = Clock::now();
  long long steps_at_print_ = 0;
};

void Runner::print_progress(const StepInfo& s) {
  const FrontSample f = sim_->measure();
  std::printf("  t %.4f s  T %.2f  Z %.2f  H %.2f  step %lld  dt %.2e  Courant %.2f  "
              "%.1f steps/s  PPE %d it\n",
              f.t, f.T, f.Z, f.H, sim_->steps(), s.dt, s.courant,
              double(sim_->steps() - steps_at_print_) / since(last_print_), s.ppe_iterations);
  std::fflush(stdout);
  last_print_ = Clock::now();
  steps_at_print_ = sim_->steps();
}

void Runner::loop() {
  std::optional<StopSignals> signals;
  if (o_.handle_signals) signals.emplace();
  steps_at_print_ = sim_->steps();
  while (sim_->time() < scene_.t_end - 1e-12) {
    const StepInfo s = sim_->step();
    add(s);
    if (sim_->steps() % scene_.front_every == 0) record();
    if (!o_.out.empty() && scene_.vtu_every > 0 && sim_->steps() % scene_.vtu_every == 0) {
      char name[64];
      std::snprintf(name, sizeof name, "/frames/frame_%06lld", sim_->steps());
      pp::write_vtu<2>(o_.out + name + ".vtu", sim_->particles(),
                       {{"number_density", sim_->number_density()}});
    }
    if (o_.checkpoint_every > 0 && sim_->steps() % o_.checkpoint_every == 0) write_checkpoint();
    if (o_.progress && since(last_print_) > 2.0) print_progress(s);
    if (const int sig = StopSignals::requested(); signals && sig != 0) {
      write_checkpoint();
      r_.signal = sig;
      r_.stop = StopSignals::name(sig);
      r_.stop_reason = StopSignals::reason(sig, "step " + std::to_string(sim_->steps()) + " (t = " +
                                               std::to_string(sim_->time()) + " s)", kApplication, o_.out);
      std::fprintf(stderr, "dam break: %s\n", r_.stop_reason.c_str());
      return;
    }
  }
  r_.completed = true;
  write_checkpoint();  // the final state: a later run may compare with it or extend it
}

RunResult Runner::finish_run() {
  if (!o_.out.empty() && scene_.vtu_every > 0) std::filesystem::create_directories(o_.out + "/frames");
  if (o_.progress)
    std::printf("dam break: %lld fluid + %lld wall + %lld dummy particles, l0 = %.4g m, solver %s, "
                "%d threads, t_end %.3g s\n",
                r_.fluid, r_.wall, r_.dummy, r_.l0, scene_.solver.c_str(), r_.threads, scene_.t_end);
  try {
    loop();
  } catch (const StopError& e) {
    r_.stop = "unstable";
    r_.stop_reason = e.what();
    std::fprintf(stderr, "dam break stopped: %s\n", e.what());
    if (!o_.out.empty()) {
      write_state(o_.out + "/last_good", *sim_);
      std::fprintf(stderr, "the last good state (t = %.6g s, step %lld) is in %s/last_good.vtu "
                   "and .csv\n", sim_->time(), sim_->steps(), o_.out.c_str());
    }
  }
  if (r_.front.back().t != sim_->time()) record();  // the state the run ended in
  r_.t = sim_->time();
  if (r_.dt_min > 1e299) r_.dt_min = 0.0;
  r_.mean_ppe_iterations = r_.steps ? double(r_.ppe_iterations) / r_.steps : 0.0;
  r_.errors = compare_with_martin_moyce(r_.front);
  r_.wall_seconds = wall_before_ + since(t0_);
  if (!o_.out.empty()) {
    front_.close();
    write_summary(o_.out + "/summary.json", r_, scene_);
    if (o_.plot) {
      const std::string args = o_.out + "/front.csv " + o_.out + "/front.png";
      if (run_plot_script("plot_dam_break.py", args) && o_.progress)
        std::printf("wrote %s/front.png\n", o_.out.c_str());
    }
  }
  if (o_.progress) print_totals();
  return r_;
}

void Runner::print_totals() const {
  const RunResult& r = r_;
  std::printf("%s: %lld steps to t = %.4g s in %.2f s (PPE %.2f s, %.1f%%; %.3f us per particle "
              "and step), mean PPE iterations %.2f\n",
              r.completed ? "done" : "stopped", r.steps, r.t, r.wall_seconds, r.ppe_seconds,
              r.step_seconds > 0 ? 100.0 * r.ppe_seconds / r.step_seconds : 0.0,
              r.steps ? 1e6 * r.step_seconds / r.steps / double(r.fluid + r.wall + r.dummy) : 0.0,
              r.mean_ppe_iterations);
  std::printf("front RMS error vs Martin & Moyce %.2f%% over %d points (T <= 3.3), height %.2f%% "
              "over %d points; front %.2f%% with the clock shifted by %.2f in T; front vs "
              "Koshizuka & Oka's experiment %.2f%% over %d points\n",
              100 * r.errors.front_rms, r.errors.front_points, 100 * r.errors.height_rms,
              r.errors.height_points, 100 * r.errors.front_rms_shifted, r.errors.front_shift,
              100 * r.errors.front_rms_ko, r.errors.front_points_ko);
}
}  // namespace

RunResult run(const Scene& scene, const RunOptions& o) {
  if (o.checkpoint_every < 0) throw Error("dam break: checkpoint_every must be >= 0");
  Runner runner(scene, o);
  runner.start_fresh();
  return runner.finish_run();
}

RunResult resume(const std::string& dir, const RunOptions& options) {
  if (dir.empty()) throw Error("dam break: --resume needs the output directory of the run");
  RunOptions o = options;
  o.out = dir;
  const std::string path = checkpoint_path(dir);
  CheckpointReader c(path, kApplication);
  const Scene scene = parse_scene(c.get_string("scene"), path + " (its scene)");
  Runner runner(scene, o);
  runner.start_resumed(c);
  return runner.finish_run();
}

}  // namespace pamg::mps::dam_break
