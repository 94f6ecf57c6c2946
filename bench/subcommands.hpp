#pragma once
// Each pamg-bench subcommand adds itself to the app; its callback stores the process exit
// status (0 when every solve converged) in exit_code.
#include <CLI/CLI.hpp>

namespace pamg::bench {

void add_poisson_compare(CLI::App& app, int& exit_code);
// Built when the applications are (it runs the MPS dam break of mps_app/).
void add_dam_break_scaling(CLI::App& app, int& exit_code);
void add_poisson_scaling(CLI::App& app, int& exit_code);  // needs pamg::particles
void add_suite(CLI::App& app, int& exit_code);            // needs pamg::particles
void add_mixing_study(CLI::App& app, int& exit_code);     // the hybrid of mps_app/
void add_matrix_read(CLI::App& app, int& exit_code);      // built beside poisson-scaling
void add_cycle_cost(CLI::App& app, int& exit_code);       // built beside poisson-scaling
void add_coarse_locality(CLI::App& app, int& exit_code);  // built beside poisson-scaling
void add_setup_profile(CLI::App& app, int& exit_code);    // the setup in SpMV-equivalents
void add_remap_profile(CLI::App& app, int& exit_code);    // the reuse path's setup, repeated

}  // namespace pamg::bench
