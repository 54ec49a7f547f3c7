#pragma once
// Subcommands of the `sempp` command line; each registers itself on the app.
#include <CLI/CLI.hpp>

namespace sempp::cli {

void add_params_command(CLI::App& app);
void add_forces_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_schema_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_ensemble_command(CLI::App& app);
void add_lammps_data_command(CLI::App& app);
void add_from_lammps_command(CLI::App& app);

}  // namespace sempp::cli
