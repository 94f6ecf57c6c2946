// pamg-mps: the particle applications. Each application or family of cases registers its own
// subcommands (verify now; dam-break, tank and hybrid later).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "pamg/error.hpp"
#include "dam_break/commands.hpp"
#include "hybrid/commands.hpp"
#include "tank/commands.hpp"
#include "verify/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pamg-mps: MPS/LSMPS particle applications on the pamg solver"};
  app.require_subcommand(1);
  pamg::mps::verify::add_commands(app);
  pamg::mps::dam_break::add_command(app);
  pamg::mps::hybrid::add_command(app);
  pamg::mps::hybrid::add_thin_layer_command(app);
  pamg::mps::tank::add_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const pamg::Error& e) {
    std::fprintf(stderr, "pamg-mps: %s\n", e.what());
    return 1;
  }
  return 0;
}
