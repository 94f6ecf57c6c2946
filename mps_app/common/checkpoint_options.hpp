#pragma once
// The command-line options of a run that checkpoints (dam-break, tank, hybrid): one wording,
// one rule (--resume excludes what would change the checkpoint's scene or directory).
#include <CLI/CLI.hpp>
#include <initializer_list>
#include <string>

namespace pamg::mps {

// Adds --checkpoint-every K (`unit`: what K counts, e.g. "steps") and --resume DIR (`appended`:
// what a resume appends to, e.g. "front.csv is appended to"; `note` ends the first's help);
// --resume excludes `scene_options`.
inline CLI::Option* add_checkpoint_options(CLI::App* sub, int& every, std::string& resume,
                                           const std::string& unit, const std::string& appended,
                                           std::initializer_list<CLI::Option*> scene_options,
                                           const std::string& note = "") {
  sub->add_option("--checkpoint-every", every,
                  "Write OUT/checkpoint.bin every K " + unit +
                      " (atomically; 0: only at the end and on SIGINT/SIGTERM)" + note)
      ->check(CLI::NonNegativeNumber);
  auto* resume_opt =
      sub->add_option("--resume", resume,
                      "Continue the run in this output directory from its checkpoint (the scene "
                      "is the checkpoint's; " + appended + "; bitwise the uninterrupted run at "
                      "the same thread count)")
          ->check(CLI::ExistingDirectory);
  // A resumed run is the checkpoint's scene and directory: nothing that would change them.
  for (auto* opt : scene_options) resume_opt->excludes(opt);
  return resume_opt;
}

}  // namespace pamg::mps
