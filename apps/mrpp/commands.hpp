#pragma once
// Each sub-command lives in its own file and registers itself on the top-level app here.
// Commands parse arguments and print; all logic lives in mrpp::core.

#include <CLI/CLI.hpp>

namespace mrpp::cli {

void add_map_command(CLI::App& app);
void add_map_generate_command(CLI::App& map_cmd);
void add_route_command(CLI::App& app);
void add_aggregate_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_planners_command(CLI::App& app);
void add_experiment_command(CLI::App& app);
void add_trial_command(CLI::App& app);

}  // namespace mrpp::cli
