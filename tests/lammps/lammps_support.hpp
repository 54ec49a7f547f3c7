#pragma once
// What the tests of sempp-lammps's styles (tests/lammps/test_*.cpp, one executable on 1 and 2 MPI
// ranks) share: the configuration of two adhering cells with a nucleus built natively and written
// as a LAMMPS data file, a quiet LAMMPS instance reading it with pair_style sem, runs under fix
// sem/bd (and fix sem/ramp plus other fixes) with their results by atom id on rank 0, and the
// scratch directory that every file the tests write goes into.
#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sempp/sim/simulation.hpp"

namespace LAMMPS_NS {
class LAMMPS;
}

namespace sempp::lammps_test {

inline constexpr const char* kScenario = R"([system]
dimension = 3
[cell_types.cell]
elements = 150
[[cells]]
center = ["-9 um", 0.0, 0.0]
[[cells]]
center = ["9 um", 0.0, 0.0]
[[stages]]
duration = 0.01
dt = 1e-3
)";
// The same with thermal noise, for the dynamics.
inline const std::string kThermal =
    "[system]\ntemperature = 298.0\n" + std::string(kScenario).substr(std::strlen("[system]\n"));

// A fresh directory under the system's temporary directory (sempp-lammps-test-XXXXXX), made by
// rank 0 on the first call, which every rank must make; main() removes it after the tests.
const std::string& scratch_dir();

int rank();

struct Fixture {
  std::string dir, scenario, data;
  std::unique_ptr<Simulation> sim;
};

// The native system: the scenario's two balls, then phi states set by hand and a nucleus.
Fixture build(const std::string& dir, const std::string& name, bool phi_states);

void write_data(const Fixture& fx);

// A quiet LAMMPS instance with sempp's styles.
LAMMPS_NS::LAMMPS* open_lammps(MPI_Comm comm);

// The commands that read `data` (a sempp lammps-data file) with its property columns and set
// pair_style sem for `scenario`.
std::vector<std::string> read_commands(const std::string& data, const std::string& scenario, int dim = 3,
                                       const std::string& boundary = "f f f");

// `columns` per-atom values v[i][0 .. columns) by atom id on rank 0, summed over ranks (each atom is
// local on exactly one); ids up to the largest left (removed atoms leave gaps).
std::vector<double> by_atom_id(LAMMPS_NS::LAMMPS* lmp, double** v, int columns);

// Runs the data file through sempp-lammps: `steps` steps of fix sem/bd (0: forces only), with
// `extra` commands before the run. Returns the per-atom forces or positions by atom id on rank 0.
std::vector<double> run_lammps(const Fixture& fx, int steps, bool positions, const std::vector<std::string>& extra = {});

// `text` written as the scenario `name` in the scratch directory, the native system built from it
// (build) and written as its data file.
Fixture prepare(const std::string& name, const std::string& text, bool phi_states);

// Writes `text` as the scenario and its initial state (with `equilibrate`, its final state after a
// native run) as the data file.
Fixture signaling_fixture(const std::string& name, const std::string& text, bool equilibrate);

// The native simulation of the fixture's scenario from a dump of sempp-lammps (sempp from-lammps).
std::unique_ptr<Simulation> from_dump(const Fixture& fx, const std::string& file, std::optional<std::uint64_t> timestep);

// A run of the data file under fix sem/bd and fix sem/ramp plus `fixes` (in that order), `dim`-D
// with `boundary`, neighbour skin `skin` (m), dumping every `dump_every` steps at full precision
// (`columns` beyond the properties); returns the dump's text and fix `id`'s global vector.
struct FixRun {
  std::string dump;
  std::vector<double> vector;
};
FixRun run_fixes(MPI_Comm comm, const Fixture& fx, int dim, const std::string& boundary, double skin,
                 const std::vector<std::string>& fixes, const std::string& id, int steps, int dump_every,
                 const std::string& dump, const std::string& columns = "");

}  // namespace sempp::lammps_test
