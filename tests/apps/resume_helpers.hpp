#pragma once
// What the kill-and-resume tests share (test_dam_break_resume, test_tank_resume,
// test_hybrid_resume): scratch directories, the pamg-mps binary run as a child process (so
// that SIGKILL, SIGINT and SIGTERM reach a real run), waiting for a run to get somewhere,
// and checkpoints compared field by field.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "common/checkpoint_file.hpp"
#include "pamg/error.hpp"

extern char** environ;

namespace resume_test {

namespace fs = std::filesystem;

inline fs::path scratch_root() {
  return fs::temp_directory_path() / ("pamg_resume_" + std::to_string(getpid()));
}

// The scratch directories go when the test program ends (kept when a test failed, to look at).
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Failed()) {
      std::error_code ec;
      fs::remove_all(scratch_root(), ec);
    }
  }
};
inline ::testing::Environment* const kScratchCleanup =
    ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

// A fresh directory <tmp>/pamg_resume_<pid>/<name> (not created; its parent is).
inline fs::path scratch(const std::string& name) {
  const fs::path p = scratch_root() / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

inline long count_lines(const fs::path& p) {
  const std::string s = slurp(p);
  return static_cast<long>(std::count(s.begin(), s.end(), '\n'));
}

// Starts pamg-mps with args; stdout to /dev/null, stderr to `err` when given (else inherited).
inline pid_t spawn(const std::vector<std::string>& args, const fs::path& err = {}) {
  std::vector<std::string> all = {PAMG_MPS_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  const std::string err_path = err.string();
  if (!err_path.empty())
    posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error(std::string("posix_spawn: ") + std::strerror(rc));
  return pid;
}

inline int wait_status(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// The exit status of a run to its end (-1 when a signal ended it).
inline int run_to_end(const std::vector<std::string>& args, const fs::path& err = {}) {
  const int st = wait_status(spawn(args, err));
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// The exit status and the stderr of a run (written to `err`).
struct Outcome {
  int status = 0;
  std::string err;
};
inline Outcome run_capture(const std::vector<std::string>& args, const fs::path& err) {
  const int status = run_to_end(args, err);
  return {status, slurp(err)};
}

// Polls ready() until it holds (true) or the run ends first or 60 s pass (false).
inline bool wait_until(pid_t pid, const std::function<bool()>& ready) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    if (ready()) return true;
    int st;
    if (waitpid(pid, &st, WNOHANG) == pid) return false;  // ended before we could stop it
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// Kills the run with sig and returns its wait status.
inline int stop(pid_t pid, int sig) {
  kill(pid, sig);
  return wait_status(pid);
}

inline nlohmann::json summary(const fs::path& out) {
  return nlohmann::json::parse(slurp(out / "summary.json"));
}

// Stops the run with sig and checks the clean stop: exit status 128 + sig, summary.json with
// the signal's name as `stop`, `completed` false and the resume command for `out` in
// `stop_reason`. Returns the summary.
inline nlohmann::json expect_clean_stop(pid_t pid, int sig, const fs::path& out) {
  const int st = stop(pid, sig);
  EXPECT_TRUE(WIFEXITED(st)) << "killed instead of stopping cleanly";
  EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 128 + sig);
  if (!fs::exists(out / "summary.json")) {
    ADD_FAILURE() << "no summary.json after the stop";
    return {};
  }
  const auto js = summary(out);
  EXPECT_EQ(js["stop"], sig == SIGINT ? "SIGINT" : "SIGTERM");
  EXPECT_EQ(js["completed"], false);
  EXPECT_NE(js["stop_reason"].get<std::string>().find("--resume " + out.string()), std::string::npos)
      << js["stop_reason"];
  return js;
}

// Every field of a checkpoint of `application`.
inline std::vector<pamg::mps::CheckpointReader::Field> checkpoint_fields(const fs::path& path,
                                                                         const char* application) {
  pamg::mps::CheckpointReader r(path.string(), application);
  return r.all_fields();
}

// One field's value as T (a trivially copyable struct or scalar).
template <class T>
T field_as(const std::vector<pamg::mps::CheckpointReader::Field>& fields, const std::string& tag) {
  for (const auto& f : fields)
    if (f.tag == tag) {
      if (f.bytes.size() != sizeof(T)) throw std::runtime_error("field " + tag + " has another size");
      T v;
      std::memcpy(&v, f.bytes.data(), sizeof(T));
      return v;
    }
  throw std::runtime_error("no field " + tag);
}

// Two checkpoints hold the same fields with the same bytes (bitwise), except those in
// `skip` (wall-clock times), which must still be there.
inline void expect_same_checkpoint(const fs::path& a, const fs::path& b, const char* application,
                                   const std::set<std::string>& skip) {
  const auto fa = checkpoint_fields(a, application), fb = checkpoint_fields(b, application);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t k = 0; k < fa.size(); ++k) {
    ASSERT_EQ(fa[k].tag, fb[k].tag);
    if (skip.count(fa[k].tag)) continue;
    EXPECT_EQ(fa[k].count, fb[k].count) << fa[k].tag;
    EXPECT_TRUE(fa[k].bytes == fb[k].bytes) << "field '" << fa[k].tag << "' differs";
  }
}

// A copy of checkpoint `from` with the field `tag` replaced by `value`, written to `to` with
// a valid checksum (a checkpoint that is whole but does not fit: another scene).
template <class T>
void edit_checkpoint(const fs::path& from, const fs::path& to, const char* application,
                     const std::string& tag, const T& value) {
  pamg::mps::CheckpointWriter w(application);
  bool found = false;
  for (const auto& f : checkpoint_fields(from, application)) {
    if (f.tag == tag) {
      w.put(f.tag, value);
      found = true;
    } else {
      w.put_raw(f.tag, f.elem, f.count, f.bytes);
    }
  }
  if (!found) throw std::runtime_error("no field " + tag + " in " + from.string());
  w.write(to.string());
}

// The message of the pamg::Error that f throws ("no error" if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const pamg::Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace resume_test
