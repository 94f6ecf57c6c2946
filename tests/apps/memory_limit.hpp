#pragma once
// The memory-refusal tests: a run under a PAMG_MEMORY_LIMIT it cannot fit.
#include <cstdlib>
#include <optional>
#include <string>

#include "pamg/error.hpp"

namespace pamg::testing {

// Runs f with PAMG_MEMORY_LIMIT = bytes (unset afterwards, whatever happens) and returns the
// message of the pamg::Error it threw, or nothing when it did not throw.
template <class F>
std::optional<std::string> refusal_under_limit(const char* bytes, F&& f) {
  ::setenv("PAMG_MEMORY_LIMIT", bytes, 1);
  struct Unset {
    ~Unset() { ::unsetenv("PAMG_MEMORY_LIMIT"); }
  } unset;
  try {
    f();
  } catch (const pamg::Error& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

}  // namespace pamg::testing
