#pragma once
#include <CLI/CLI.hpp>

namespace pamg::mps::hybrid {
// pamg-mps hybrid --pe P --method hybrid|fvm|fvm2|mc [--scene F] [--resolution K] --out DIR
void add_command(CLI::App& app);
// pamg-mps hybrid-thin-layer [--scene F] --out CSV (hybrid/thin_layer_command.cpp)
void add_thin_layer_command(CLI::App& app);
}  // namespace pamg::mps::hybrid
