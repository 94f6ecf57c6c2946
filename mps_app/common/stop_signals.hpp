#pragma once
// Clean stops of long runs: while a StopSignals object lives, SIGINT and SIGTERM do not kill
// the process but set a flag that the time loop polls between steps (then it writes a
// checkpoint and its summary and returns). A second signal of the same kind kills as usual
// (the handler is one-shot), so a run stuck inside a step can still be interrupted.
#include <string>

namespace pamg::mps {

class StopSignals {
 public:
  StopSignals();   // installs the handlers, clears any earlier request
  ~StopSignals();  // restores the previous handlers
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // 0 when no stop was requested, else the signal number (SIGINT or SIGTERM).
  static int requested();
  // "SIGINT", "SIGTERM" or "signal N".
  static const char* name(int signal);
  // The summary's stop_reason: "stopped by SIGTERM after <progress>; continue with pamg-mps
  // <application> --resume <out>".
  static std::string reason(int signal, const std::string& progress, const std::string& application,
                            const std::string& out);
};

}  // namespace pamg::mps
