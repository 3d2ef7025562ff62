// apps/facet/main.cpp — the facet command line: parse, dispatch to one subcommand, map errors
// to exit codes (0 success, 1 a check failed, 2 bad usage or bad input).
#include <cstdio>
#include <exception>

#include <fmt/format.h>

#include "commands.h"
#include "facet/render/distributed.h"
#include "options.h"
#include "facet/error.h"

int main(int argc, char** argv) {
  CLI::App app{"facet — the microfacet BRDF toolkit: Disney BRDF evaluation, sampling, verification, plots and a path tracer"};
  app.set_version_flag("--version", std::string("facet ") + FACET_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  facet render\n"
      "  facet verify --model principled\n"
      "  facet plot polar roughness=0.3\n"
      "  facet bake museum.exr --out museum-ibl\n"
      "  facet brdf eval --model disney2012 --in queries.csv --out f.csv\n"
      "  printf 'roughness,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z\\n0.3,0,0,1,0.6,0,0.8\\n' | facet brdf eval\n"
      "Run 'facet COMMAND --help' for a command's options.");

  std::vector<facet::cli::Command> commands;
  facet::cli::add_brdf_commands(app, commands);
  facet::cli::add_verify_command(app, commands);
  facet::cli::add_plot_command(app, commands);
  facet::cli::add_render_command(app, commands);
  facet::cli::add_fit_command(app, commands);
  facet::cli::add_bake_command(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line in facet's format, with a suggestion for a near-miss option; under mpirun every
    // rank parses the same arguments, and rank 0 says it for all.
    if (facet::launched_rank() == 0) fmt::print(stderr, "facet: error: {}\n", facet::cli::one_line_parse_error(e, app));
    return 2;
  }

  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
    fmt::print(stderr, "facet: error: no command given (see facet --help)\n");
    return 2;
  } catch (const facet::InputError& e) {
    // Under mpirun the render command agrees on one failing rank before throwing (rank 0's line);
    // any other command runs whole on every rank, each with the same error: rank 0 says it.
    if (facet::launched_rank() == 0) fmt::print(stderr, "facet: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "facet: internal error: {}\n", e.what());
    return 3;
  }
}
