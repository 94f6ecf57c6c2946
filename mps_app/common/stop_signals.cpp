#include "common/stop_signals.hpp"

#include <csignal>
#include <cstdio>

namespace pamg::mps {

namespace {
volatile std::sig_atomic_t g_requested = 0;
struct sigaction g_old_int, g_old_term;

extern "C" void on_stop_signal(int sig) { g_requested = sig; }
}  // namespace

StopSignals::StopSignals() {
  g_requested = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // one-shot: the second Ctrl-C kills
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

int StopSignals::requested() { return g_requested; }

const char* StopSignals::name(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  static thread_local char buf[32];
  std::snprintf(buf, sizeof buf, "signal %d", signal);
  return buf;
}

std::string StopSignals::reason(int signal, const std::string& progress,
                                const std::string& application, const std::string& out) {
  return std::string("stopped by ") + name(signal) + " after " + progress +
         (out.empty() ? "" : "; continue with pamg-mps " + application + " --resume " + out);
}

}  // namespace pamg::mps
