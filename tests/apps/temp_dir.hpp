#pragma once
// A scratch path for one test program: the process id in the name keeps two runs of the same
// test (two worktrees, two CI jobs on one machine) from writing into each other's directory.
#include <unistd.h>

#include <filesystem>
#include <string>

inline std::filesystem::path test_temp_dir(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()));
}
