// The `sempp` command line.
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "sempp/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"sempp " SEMPP_VERSION ": the subcellular element model SEM++ (Milde et al. 2014)"};
  app.set_version_flag("--version", "sempp " SEMPP_VERSION);
  app.require_subcommand(0, 1);
  sempp::cli::add_params_command(app);
  sempp::cli::add_forces_command(app);
  sempp::cli::add_run_command(app);
  sempp::cli::add_ensemble_command(app);
  sempp::cli::add_check_command(app);
  sempp::cli::add_schema_command(app);
  sempp::cli::add_render_command(app);
  sempp::cli::add_view_command(app);
  sempp::cli::add_lammps_data_command(app);
  sempp::cli::add_from_lammps_command(app);
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) {
      std::cout << app.help();
      return 0;
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const sempp::InputError& e) {
    std::cerr << "sempp: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "sempp: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
