// The stirred tank survives being stopped (issue 13): a run killed with SIGKILL and resumed
// ends bitwise where an uninterrupted run ends (1 thread: every checkpoint field but the
// wall-clock times, torque.csv and liquid_final.csv byte for byte), SIGTERM stops it cleanly
// with a checkpoint and a summary that says why, and a bad --resume is a clear error naming
// the file. The runs go through the pamg-mps binary, at 1000 particles for 5 steps.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <cmath>
#include <csignal>

#include "flow/projection.hpp"
#include "resume_helpers.hpp"
#include "tank/checkpoint.hpp"
#include "tank/driver.hpp"

namespace fs = std::filesystem;
using namespace resume_test;

namespace {

// About 1000 liquid particles, 23 steps per revolution: 0.2 revolutions are 5 steps, a
// checkpoint after steps 2 and 4.
std::vector<std::string> run_args(const fs::path& out, const char* revolutions = "0.2") {
  return {"tank", "--particles", "1000", "--revolutions", revolutions, "--threads", "1", "--quiet",
          "--no-plot", "--checkpoint-every", "2", "--out", out.string()};
}

std::vector<std::string> resume_args(const fs::path& out) {
  return {"tank", "--resume", out.string(), "--threads", "1", "--quiet", "--no-plot",
          "--checkpoint-every", "2"};
}

// Wall-clock times: the only fields a resumed run may differ in.
const std::set<std::string> kTimes = {"result", "pressure_seconds", "viscous_seconds",
                                      "step_seconds", "wall_seconds"};

const fs::path& reference_run() {
  static const fs::path out = [] {
    const fs::path o = scratch("tank_reference");
    EXPECT_EQ(run_to_end(run_args(o)), 0);
    return o;
  }();
  return out;
}

long checkpoint_step(const fs::path& out) {
  return field_as<long>(checkpoint_fields(out / "checkpoint.bin", "tank"), "step");
}

void expect_same_as_reference(const fs::path& out) {
  const fs::path& ref = reference_run();
  EXPECT_EQ(slurp(ref / "torque.csv"), slurp(out / "torque.csv"))
      << "torque.csv differs: " << count_lines(ref / "torque.csv") << " lines vs "
      << count_lines(out / "torque.csv");
  EXPECT_EQ(slurp(ref / "liquid_final.csv"), slurp(out / "liquid_final.csv"));
  expect_same_checkpoint(ref / "checkpoint.bin", out / "checkpoint.bin", "tank", kTimes);
  // The run's totals but its times.
  const auto a = field_as<pamg::mps::tank::DriveResult>(checkpoint_fields(ref / "checkpoint.bin", "tank"), "result");
  const auto b = field_as<pamg::mps::tank::DriveResult>(checkpoint_fields(out / "checkpoint.bin", "tank"), "result");
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.revolutions, b.revolutions);
  EXPECT_EQ(a.torque, b.torque);
  EXPECT_EQ(a.power_number, b.power_number);
  const auto js = summary(out), jr = summary(ref);
  EXPECT_EQ(js["stop"], "completed");
  EXPECT_EQ(js["completed"], true);
  for (const char* key : {"steps", "torque", "power_number", "pressure_iterations", "viscous_iterations"})
    EXPECT_EQ(js[key], jr[key]) << key;
}

}  // namespace

TEST(TankResume, KilledWithSigkillAndResumedMatchesTheUninterruptedRunBitwise) {
  const fs::path& ref = reference_run();
  const long lines = count_lines(ref / "torque.csv");
  ASSERT_EQ(lines, 6);  // the header and 5 steps
  const fs::path out = scratch("tank_killed");
  const pid_t pid = spawn(run_args(out), out.string() + ".err");
  // After step 3: the checkpoint of step 2 and a row after it (it must not come twice).
  ASSERT_TRUE(wait_until(pid, [&] {
    return fs::exists(out / "checkpoint.bin") && count_lines(out / "torque.csv") >= 4;
  })) << "the run ended before it could be killed";
  const int st = stop(pid, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const long at = checkpoint_step(out);
  EXPECT_GE(at, 2);
  EXPECT_LT(count_lines(out / "torque.csv"), lines);
  ASSERT_EQ(run_to_end(resume_args(out), out.string() + ".err"), 0) << slurp(out.string() + ".err");
  expect_same_as_reference(out);
  EXPECT_EQ(summary(out)["resumed_from_step"], at);
}

TEST(TankResume, SigtermStopsWithACheckpointAndASummaryAndResumesToTheSameEnd) {
  reference_run();
  const fs::path out = scratch("tank_sigterm");
  const pid_t pid = spawn(run_args(out), out.string() + ".err");
  ASSERT_TRUE(wait_until(pid, [&] { return count_lines(out / "torque.csv") >= 2; }))
      << "the run ended before it could be stopped";
  const auto js = expect_clean_stop(pid, SIGTERM, out);
  ASSERT_FALSE(js.empty());
  // The checkpoint is the state the run stopped in (not the last periodic one).
  EXPECT_EQ(checkpoint_step(out), js["steps"].get<long>());
  EXPECT_EQ(count_lines(out / "torque.csv"), 1 + js["steps"].get<long>());
  ASSERT_EQ(run_to_end(resume_args(out), out.string() + ".err"), 0) << slurp(out.string() + ".err");
  expect_same_as_reference(out);
}

TEST(TankResume, BadCheckpointsAreClearErrorsNamingTheFile) {
  // A run of 2 steps to spoil (its final checkpoint and torque.csv).
  const fs::path ref = scratch("tank_short");
  ASSERT_EQ(run_to_end(run_args(ref, "0.05")), 0);
  ASSERT_EQ(count_lines(ref / "torque.csv"), 3);
  auto resume_error = [](const fs::path& dir) {
    const auto r = run_capture(resume_args(dir), dir.string() + ".err");
    EXPECT_EQ(r.status, 1) << r.err;  // an error, not a crash
    return r.err;
  };
  auto copy_of_reference = [&](const std::string& name) {
    const fs::path d = scratch(name);
    fs::copy(ref, d, fs::copy_options::recursive);
    return d;
  };
  // No checkpoint.
  const fs::path empty = scratch("tank_empty");
  fs::create_directories(empty);
  EXPECT_NE(resume_error(empty).find((empty / "checkpoint.bin").string()), std::string::npos);
  // Another application's checkpoint.
  const fs::path foreign = copy_of_reference("tank_foreign");
  pamg::mps::CheckpointWriter("dam-break").write((foreign / "checkpoint.bin").string());
  EXPECT_NE(resume_error(foreign).find("written by 'dam-break', not by 'tank'"), std::string::npos);
  // Truncated, and one flipped byte.
  const std::string good = slurp(ref / "checkpoint.bin");
  const fs::path cut = copy_of_reference("tank_truncated");
  std::ofstream(cut / "checkpoint.bin", std::ios::binary | std::ios::trunc) << good.substr(0, good.size() / 2);
  std::string e = resume_error(cut);
  EXPECT_NE(e.find((cut / "checkpoint.bin").string()), std::string::npos) << e;
  EXPECT_NE(e.find("checksum"), std::string::npos) << e;
  const fs::path flipped = copy_of_reference("tank_flipped");
  std::string bad = good;
  bad[bad.size() / 3] ^= 0x01;
  std::ofstream(flipped / "checkpoint.bin", std::ios::binary | std::ios::trunc) << bad;
  EXPECT_NE(resume_error(flipped).find("checksum"), std::string::npos);
  // Another scene: a whole checkpoint whose scene builds 1500 particles, not the 1000 it holds.
  const fs::path other = copy_of_reference("tank_other_scene");
  edit_checkpoint(ref / "checkpoint.bin", other / "checkpoint.bin", "tank", "particles", 1500);
  e = resume_error(other);
  EXPECT_NE(e.find((other / "checkpoint.bin").string()), std::string::npos) << e;
  EXPECT_NE(e.find("another scene"), std::string::npos) << e;
  // A run that ended steady: nothing to resume (the loop would step past its end).
  const fs::path steady = copy_of_reference("tank_steady");
  auto done = field_as<pamg::mps::tank::DriveResult>(checkpoint_fields(ref / "checkpoint.bin", "tank"), "result");
  done.steady = true;
  edit_checkpoint(ref / "checkpoint.bin", steady / "checkpoint.bin", "tank", "result", done);
  EXPECT_NE(resume_error(steady).find("nothing to resume"), std::string::npos);
  // The checkpoint beside another run's torque.csv (same length, other values), and beside
  // a torque.csv shorter than the checkpoint's (rows lost).
  const fs::path csv = copy_of_reference("tank_other_csv");
  std::string rows = slurp(csv / "torque.csv");
  rows[rows.size() / 2] = rows[rows.size() / 2] == '1' ? '2' : '1';
  std::ofstream(csv / "torque.csv", std::ios::binary | std::ios::trunc) << rows;
  e = resume_error(csv);
  EXPECT_NE(e.find((csv / "torque.csv").string()), std::string::npos) << e;
  EXPECT_NE(e.find("another run"), std::string::npos) << e;
  std::ofstream(csv / "torque.csv", std::ios::binary | std::ios::trunc) << rows.substr(0, rows.size() / 2);
  e = resume_error(csv);
  EXPECT_NE(e.find("rows would be lost"), std::string::npos) << e;
}

// The torque-steadiness detector across a resume: the time loop with a step that holds the
// liquid still (a test double, as in test_tank_run.cpp: the torque then repeats each
// revolution and the run ends steady after about 1.3 revolutions), stopped by a SIGTERM
// raised in the middle of the first revolution and resumed in-process, must stop at the same
// step as the run that was not stopped: the detector's decision after the resume reads the
// records from before it.
namespace {
namespace tank = pamg::mps::tank;

struct StillRun {
  tank::DriveResult result;
  std::string csv;
};

StillRun still_run(const fs::path& out, long raise_at, bool resume) {
  tank::SceneRecipe recipe;
  recipe.text = "[particles]\nparticles = 3000\n[run]\nrevolutions = 3.0\nsteady_tolerance = 0.05\n"
                "courant = 2.0\n[output]\nvtu_per_revolution = 0\n";
  recipe.name = "still.toml";
  auto ck = resume ? tank::TankCheckpoints::resume(out.string(), 3, true)
                   : std::make_unique<tank::TankCheckpoints>(recipe, out.string(), 3, true);
  const tank::Scene s = tank::make_scene(ck->recipe());
  tank::TankState st;
  tank::prepare(s, st);
  pamg::mps::flow::FlowParams<3> fp;
  fp.spacing = st.spacing;
  fp.radius = s.radius;
  fp.dt = st.dt;
  pamg::mps::flow::FlowSolver<3> solver(st.geometry.walls, fp, st.position, st.velocity);
  long repaired = 0, degenerate = 0, calls = 0;
  ck->attach(solver, repaired, degenerate);
  const tank::FlowStep still = [&](tank::TankState&, double) {
    if (++calls == raise_at) std::raise(SIGTERM);  // handled: a stop after this step
    return tank::StepReport{3, 0.0, 6, 0.0};
  };
  tank::RunOptions o{out.string(), false, false, ck.get()};
  StillRun r{tank::drive(s, st, still, o), ""};
  r.csv = slurp(out / "torque.csv");
  return r;
}
}  // namespace

TEST(TankResume, SteadinessDetectorContinuesAcrossAResume) {
  const fs::path whole = scratch("tank_still_whole"), stopped = scratch("tank_still_stopped");
  const StillRun ref = still_run(whole, -1, false);
  ASSERT_TRUE(ref.result.steady);
  ASSERT_GT(ref.result.revolutions, 1.0);
  const long at = ref.result.steps / 2;  // within the first revolution+: before it can be steady
  const StillRun first = still_run(stopped, at, false);
  EXPECT_FALSE(first.result.steady);
  EXPECT_EQ(first.result.steps, at);
  EXPECT_EQ(summary(stopped)["stop"], "SIGTERM");
  const StillRun rest = still_run(stopped, -1, true);
  EXPECT_TRUE(rest.result.steady);
  EXPECT_EQ(rest.result.steps, ref.result.steps);
  EXPECT_EQ(rest.result.torque, ref.result.torque);
  EXPECT_EQ(rest.csv, ref.csv);
  EXPECT_EQ(summary(stopped)["resumed_from_step"], at);
  // Every step's wall torque came back from the checkpoint (TorqueRecords): the summary's
  // last-revolution mean is the uninterrupted run's.
  EXPECT_EQ(summary(stopped)["np_re_wall"], summary(whole)["np_re_wall"]);
  // And a run that ended steady is not resumed.
  EXPECT_NE(error_of([&] { still_run(stopped, -1, true); }).find("nothing to resume"), std::string::npos);
}

// The quasi-static run has no checkpoint, but a SIGTERM still ends it cleanly (its item of
// issue 10's run control): the step under way ends, summary.json says it was interrupted, where,
// and how many steps were done (one quasi_static.csv row each, with the step's iterations), and
// the exit status is 128 + SIGTERM. 1000 particles, two angles of 400 steps: it cannot end first.
TEST(TankResume, QuasiStaticSigtermWritesTheSummaryOfTheStepsDone) {
  const fs::path out = scratch("tank_quasi_static_sigterm");
  fs::create_directories(out);
  const fs::path scene = out / "scene.toml";
  std::ofstream(scene) << "[quasi_static]\nangles = 2\nmin_steps = 400\nmax_steps = 400\npressure_keep = 0.9\n";
  const pid_t pid = spawn({"tank", "--scene", scene.string(), "--quasi-static", "--particles", "1000", "--threads",
                           "1", "--quiet", "--no-plot", "--out", out.string()},
                          out.string() + ".err");
  ASSERT_TRUE(wait_until(pid, [&] { return count_lines(out / "quasi_static.csv") >= 3; }))
      << "the run ended before it could be stopped: " << slurp(out.string() + ".err");
  const int st = stop(pid, SIGTERM);
  ASSERT_TRUE(WIFEXITED(st)) << "killed instead of stopping cleanly";
  EXPECT_EQ(WEXITSTATUS(st), 128 + SIGTERM);
  ASSERT_TRUE(fs::exists(out / "summary.json")) << slurp(out.string() + ".err");
  const auto js = summary(out);
  EXPECT_EQ(js["stop"], "SIGTERM");
  EXPECT_EQ(js["completed"], false);
  EXPECT_EQ(js["steady"], false);
  const std::string why = js["stop_reason"];
  EXPECT_EQ(why.rfind("interrupted: stopped by SIGTERM after angle 0.00 deg (1 of 2), step ", 0), 0u) << why;
  const long steps = js["steps"].get<long>();
  EXPECT_GE(steps, 2);
  EXPECT_LT(steps, 400);
  EXPECT_EQ(count_lines(out / "quasi_static.csv"), 1 + steps);  // every step done has its row
  ASSERT_EQ(js["angles"].size(), 1u);
  EXPECT_EQ(js["angles"][0]["steps"], steps);
  EXPECT_TRUE(std::isfinite(js["np_re"].get<double>()));
  EXPECT_TRUE(fs::exists(out / "liquid_final.csv"));  // for --torque-balance
  // The per-step iterations: the last two columns, positive on every row.
  std::ifstream csv(out / "quasi_static.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_NE(line.find(",dp_max,pressure_iterations,viscous_iterations"), std::string::npos) << line;
  while (std::getline(csv, line)) {
    const auto last = line.rfind(','), before = line.rfind(',', last - 1);
    EXPECT_GT(std::stoi(line.substr(before + 1, last - before - 1)), 0) << line;
    EXPECT_GT(std::stoi(line.substr(last + 1)), 0) << line;
  }
}
