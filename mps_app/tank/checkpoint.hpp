#pragma once
// Runs of the stirred tank that survive being stopped (issue 13): OUT/checkpoint.bin every K
// steps (common/checkpoint_file: written atomically, read back with every field checked), a
// clean stop on SIGINT/SIGTERM after the current step (checkpoint + summary.json with the stop
// reason), and --resume OUT continuing from the last checkpoint, bitwise at the same thread
// count, appending to torque.csv.
//
// What the checkpoint holds: the scene as the command line made it (SceneRecipe: the scene
// file's text and the overrides), the step, the flow solver's state (flow/checkpoint.cpp), the
// liquid in TankState, the torque-steadiness detector's history (fed again on resume), every
// step's torques by route (TorqueRecords, for the summary's means), the loop's totals and torque.csv's mark. The impeller's position is not stored but replayed
// (Walls::advance once per step, as the run did: bitwise the same, and checked against the
// stored angle); the mirrors, neighbours and solver hierarchies are rebuilt by every step.
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/checkpoint_file.hpp"
#include "common/stop_signals.hpp"
#include "tank/driver.hpp"

namespace pamg::mps::flow {
template <int D>
class FlowSolver;
}  // namespace pamg::mps::flow

namespace pamg::mps::tank {

// The scene of a run as its command line built it: the --scene file's text (empty: the
// defaults) and the overrides (0: none).
struct SceneRecipe {
  std::string text, name;
  int particles = 0;
  double revolutions = 0.0;
};
Scene make_scene(const SceneRecipe& r);

// The variables of drive()'s loop that a resumed run continues from.
struct DriveLoop {
  SteadyTorque& steady;
  DriveResult& result;
  double& pressure_seconds;
  double& viscous_seconds;
  double& step_seconds;
  long& pressure_iterations;
  long& viscous_iterations;
  TorqueRecords& records;
};

class TankCheckpoints {
 public:
  // A fresh run into out: a checkpoint every `every` steps (0: at the end and on a signal).
  TankCheckpoints(SceneRecipe recipe, std::string out, int every, bool handle_signals);
  // The run in out, from out/checkpoint.bin (throws pamg::Error naming the file for a missing,
  // corrupt, truncated or foreign one).
  static std::unique_ptr<TankCheckpoints> resume(const std::string& out, int every,
                                                 bool handle_signals);
  ~TankCheckpoints();

  const SceneRecipe& recipe() const { return recipe_; }
  const std::string& out() const { return out_; }
  // run(): the flow solver and the step's counters, whose state goes into the checkpoints.
  void attach(flow::FlowSolver<3>& solver, long& repaired, long& degenerate);
  // drive(), before the loop: resumed, restores everything and opens torque.csv cut back to
  // the checkpoint for appending; returns the first step to run (1 for a fresh run, when
  // torque.csv is left to drive()).
  long begin(TankState& st, const DriveLoop& loop, std::ofstream& csv);
  // drive(), after step n (its torques are in loop.records, the detector fed from them): a
  // checkpoint when due; true when a stop signal came (then the checkpoint is written).
  bool after_step(long n, double revolutions, const TankState& st, const DriveLoop& loop);
  // drive(), after the loop: the final checkpoint (unless the signal stop wrote it); adds the
  // earlier runs' seconds to the result.
  void end(const TankState& st, const DriveLoop& loop);
  // summary.json: stop, stop_reason, completed, resumed_from_step, checkpoint_every.
  void annotate(nlohmann::ordered_json& j, const DriveResult& r) const;
  // The signal that stopped the run, 0 if none.
  int signal() const { return signal_; }

 private:
  void write(long n, const TankState& st, const DriveLoop& loop, double wall_seconds);

  SceneRecipe recipe_;
  std::string out_;
  int every_ = 0;
  bool handle_signals_ = false;
  std::unique_ptr<CheckpointReader> reader_;  // a resume, until begin() has read it
  flow::FlowSolver<3>* solver_ = nullptr;
  long* repaired_ = nullptr;
  long* degenerate_ = nullptr;
  std::optional<StopSignals> signals_;
  std::string csv_path_;
  long resumed_from_ = -1;
  double wall_before_ = 0.0;
  long long t0_ns_ = 0;  // steady_clock at begin()
  int signal_ = 0;
  std::string stop_reason_;
};

}  // namespace pamg::mps::tank
