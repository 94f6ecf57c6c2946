// pamg-bench: the comparison and scaling drivers. One subcommand per study, each writing CSV
// with the machine, thread count and commit in its header:
//   pamg-bench poisson-compare --n 1000000 --solvers pa-amg,boomeramg --csv out.csv
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "pamg/error.hpp"
#include "subcommands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pamg-bench: PA-AMG against its peers (hypre BoomerAMG, unpreconditioned, direct)"};
  app.require_subcommand(1);
  int exit_code = 0;
  pamg::bench::add_poisson_compare(app, exit_code);
  pamg::bench::add_setup_profile(app, exit_code);
  pamg::bench::add_remap_profile(app, exit_code);
#ifdef PAMG_HAVE_DAM_BREAK
  pamg::bench::add_dam_break_scaling(app, exit_code);
  pamg::bench::add_mixing_study(app, exit_code);
#endif
#ifdef PAMG_BENCH_POISSON_SCALING
  pamg::bench::add_poisson_scaling(app, exit_code);
  pamg::bench::add_suite(app, exit_code);
  pamg::bench::add_matrix_read(app, exit_code);
  pamg::bench::add_cycle_cost(app, exit_code);
  pamg::bench::add_coarse_locality(app, exit_code);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    // pamg::Error (bad solver name, bad size, unwritable CSV) and anything else: say it, fail.
    std::fprintf(stderr, "pamg-bench: error: %s\n", e.what());
    return 2;
  }
  return exit_code;
}
