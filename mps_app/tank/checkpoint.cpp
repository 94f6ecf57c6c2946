#include "tank/checkpoint.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "flow/projection.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::tank {

namespace {
constexpr const char* kApplication = "tank";

std::string checkpoint_path(const std::string& out) { return out + "/checkpoint.bin"; }

long long now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

Scene make_scene(const SceneRecipe& r) {
  Scene s = r.text.empty() ? Scene{} : parse_scene(r.text, r.name);
  if (r.particles > 0) s.particles = r.particles;
  if (r.revolutions > 0.0) s.revolutions = r.revolutions;
  s.validate();  // the command line can push a value out of range too
  return s;
}

TankCheckpoints::TankCheckpoints(SceneRecipe recipe, std::string out, int every,
                                 bool handle_signals)
    : recipe_(std::move(recipe)), out_(std::move(out)), every_(every),
      handle_signals_(handle_signals), csv_path_(out_ + "/torque.csv") {
  if (every < 0) throw Error("tank: --checkpoint-every must be >= 0, got " + std::to_string(every));
  if (out_.empty()) throw Error("tank: checkpoints need an output directory");
}

TankCheckpoints::~TankCheckpoints() = default;

std::unique_ptr<TankCheckpoints> TankCheckpoints::resume(const std::string& out, int every,
                                                         bool handle_signals) {
  if (out.empty()) throw Error("tank: --resume needs the output directory of the run");
  auto reader = std::make_unique<CheckpointReader>(checkpoint_path(out), kApplication);
  SceneRecipe r;
  r.text = reader->get_string("scene_text");
  r.name = reader->get_string("scene_name");
  r.particles = reader->get<int>("particles");
  r.revolutions = reader->get<double>("revolutions");
  auto c = std::make_unique<TankCheckpoints>(std::move(r), out, every, handle_signals);
  c->reader_ = std::move(reader);
  return c;
}

void TankCheckpoints::attach(flow::FlowSolver<3>& solver, long& repaired, long& degenerate) {
  solver_ = &solver;
  repaired_ = &repaired;
  degenerate_ = &degenerate;
}

long TankCheckpoints::begin(TankState& st, const DriveLoop& loop, std::ofstream& csv) {
  if (!solver_) throw Error("tank: checkpoints need the flow solver (attach) before the loop");
  if (handle_signals_) signals_.emplace();
  t0_ns_ = now_ns();
  if (!reader_) {
    // A fresh run: a checkpoint left in out by an earlier run is not this run's.
    std::error_code ec;
    std::filesystem::remove(checkpoint_path(out_), ec);
    return 1;
  }
  CheckpointReader& c = *reader_;
  const long n = c.get<long>("step");
  const double angle = c.get<double>("impeller_angle");
  solver_->load_state(c);
  auto position = c.get_points<3>("position");
  auto velocity = c.get_points<3>("velocity");
  auto pressure = c.get_vector<double>("pressure");
  *repaired_ = c.get<long>("repaired");
  *degenerate_ = c.get<long>("degenerate");
  const auto result = c.get<DriveResult>("result");
  const double sums[3] = {c.get<double>("pressure_seconds"), c.get<double>("viscous_seconds"),
                          c.get<double>("step_seconds")};
  const long iterations[2] = {c.get<long>("pressure_iterations"), c.get<long>("viscous_iterations")};
  TorqueRecords records{c.get_vector<double>("records_revolutions"), c.get_vector<double>("records_wall"),
                        c.get_vector<double>("records_control_1"), c.get_vector<double>("records_control_2")};
  wall_before_ = c.get<double>("wall_seconds");
  const auto mark = c.get<FileMark>("torque_csv");
  c.finish();
  if (position.size() != st.position.size() || velocity.size() != st.position.size() ||
      pressure.size() != st.position.size())
    c.fail(std::to_string(position.size()) + " liquid particles, the scene builds " +
           std::to_string(st.position.size()));
  if (n < 1 || result.steps != n) c.fail("step " + std::to_string(n) + " of a run of " + std::to_string(result.steps));
  const auto steps = static_cast<std::size_t>(n);
  if (records.revolutions.size() != steps || records.wall.size() != steps ||
      (records.control_1.size() != 0 && records.control_1.size() != steps) ||
      records.control_2.size() != records.control_1.size())
    c.fail("step " + std::to_string(n) + " with " + std::to_string(records.wall.size()) + " wall and " +
           std::to_string(records.control_1.size()) + " control records: not one record per step");
  if (result.steady)
    throw Error("resume: the run in " + out_ + " is complete (the torque was steady after " +
                std::to_string(n) + " steps); nothing to resume");
  // The impeller turned as the run turned it: step by step (bitwise the run's polygons).
  for (long k = 0; k < n; ++k) st.geometry.advance(st.dt);
  if (st.geometry.impeller_angle != angle)
    c.fail("the impeller's angle after " + std::to_string(n) + " steps is not the stored one "
           "(a checkpoint of another scene?)");
  st.position = std::move(position);
  st.velocity = std::move(velocity);
  st.pressure = std::move(pressure);
  for (std::size_t k = 0; k < records.revolutions.size(); ++k)
    loop.steady.add(records.revolutions[k], records.watched(k));
  loop.result = result;
  loop.records = std::move(records);
  loop.pressure_seconds = sums[0];
  loop.viscous_seconds = sums[1];
  loop.step_seconds = sums[2];
  loop.pressure_iterations = iterations[0];
  loop.viscous_iterations = iterations[1];
  restore_file(csv_path_, mark);
  csv.open(csv_path_, std::ios::app);
  if (!csv) throw Error("tank: cannot append to " + csv_path_);
  resumed_from_ = n;
  reader_.reset();
  std::fprintf(stderr, "tank: resumed from %s at step %ld (%.4g revolutions)\n",
               checkpoint_path(out_).c_str(), n, result.revolutions);
  return n + 1;
}

void TankCheckpoints::write(long n, const TankState& st, const DriveLoop& loop,
                            double wall_seconds) {
  CheckpointWriter c(kApplication);
  c.put("scene_text", recipe_.text);
  c.put("scene_name", recipe_.name);
  c.put("particles", recipe_.particles);
  c.put("revolutions", recipe_.revolutions);
  c.put("step", n);
  c.put("impeller_angle", st.geometry.impeller_angle);
  solver_->save_state(c);
  c.put_points<3>("position", st.position);
  c.put_points<3>("velocity", st.velocity);
  c.put("pressure", st.pressure);
  c.put("repaired", *repaired_);
  c.put("degenerate", *degenerate_);
  c.put("result", loop.result);
  c.put("pressure_seconds", loop.pressure_seconds);
  c.put("viscous_seconds", loop.viscous_seconds);
  c.put("step_seconds", loop.step_seconds);
  c.put("pressure_iterations", loop.pressure_iterations);
  c.put("viscous_iterations", loop.viscous_iterations);
  c.put("records_revolutions", loop.records.revolutions);
  c.put("records_wall", loop.records.wall);
  c.put("records_control_1", loop.records.control_1);
  c.put("records_control_2", loop.records.control_2);
  c.put("wall_seconds", wall_seconds);
  c.put("torque_csv", mark_file(csv_path_));
  c.write(checkpoint_path(out_));
}

bool TankCheckpoints::after_step(long n, double revolutions, const TankState& st, const DriveLoop& loop) {
  const double wall = wall_before_ + 1e-9 * static_cast<double>(now_ns() - t0_ns_);
  if (signals_) {
    if (const int sig = StopSignals::requested(); sig != 0) {
      write(n, st, loop, wall);
      signal_ = sig;
      char progress[96];
      std::snprintf(progress, sizeof progress, "step %ld (%.6g revolutions)", n, revolutions);
      stop_reason_ = StopSignals::reason(sig, progress, kApplication, out_);
      std::fprintf(stderr, "tank: %s\n", stop_reason_.c_str());
      return true;
    }
  }
  if (every_ > 0 && n % every_ == 0) write(n, st, loop, wall);
  return false;
}

void TankCheckpoints::end(const TankState& st, const DriveLoop& loop) {
  const double wall = wall_before_ + 1e-9 * static_cast<double>(now_ns() - t0_ns_);
  loop.result.seconds = wall;
  // The final state: a later run may compare with it (the tests do).
  if (signal_ == 0 && loop.result.steps > 0) write(loop.result.steps, st, loop, wall);
  signals_.reset();
}

void TankCheckpoints::annotate(nlohmann::ordered_json& j, const DriveResult& r) const {
  j["completed"] = signal_ == 0;
  j["stop"] = signal_ ? StopSignals::name(signal_) : "completed";
  j["stop_reason"] = signal_ ? stop_reason_
                     : r.steady ? "the torque is steady (summary.steady_tolerance)"
                                : "the scene's revolutions are done before the torque is steady";
  j["resumed_from_step"] = resumed_from_;
  j["checkpoint_every"] = every_;
}

}  // namespace pamg::mps::tank
