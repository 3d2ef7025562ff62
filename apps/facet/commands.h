// apps/facet/commands.h — each subcommand registers its options and a run function. The run
// functions only translate options into library calls (facet/analysis) and print.
#pragma once

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

namespace facet::cli {

struct Command {
  CLI::App* app;
  std::function<int()> run;  // returns the exit code
};

void add_brdf_commands(CLI::App& root, std::vector<Command>& commands);
void add_verify_command(CLI::App& root, std::vector<Command>& commands);
void add_plot_command(CLI::App& root, std::vector<Command>& commands);
void add_render_command(CLI::App& root, std::vector<Command>& commands);
void add_fit_command(CLI::App& root, std::vector<Command>& commands);
void add_bake_command(CLI::App& root, std::vector<Command>& commands);

}  // namespace facet::cli
