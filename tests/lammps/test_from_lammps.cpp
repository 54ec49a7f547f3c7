// sempp from-lammps: a dump of sempp-lammps (full precision) becomes the same native elements; a
// thermal run under LAMMPS continues natively from its last snapshot (also as a scenario's
// [initial] checkpoint); bad dumps name the file, the line and what was expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lammps_support.hpp"
#include "sempp/core/error.hpp"
#include "sempp/io/checkpoint.hpp"
#include "sempp/io/files.hpp"
#include "sempp/io/lammps_data.hpp"
#include "sempp/io/scenario_file.hpp"

using namespace sempp;
using namespace sempp::lammps_test;

namespace {

// Dumps every `every` steps into `file`, the columns sempp from-lammps reads, at full precision.
std::vector<std::string> dump_commands(const std::string& file, int every) {
  return {"dump d all custom " + std::to_string(every) + " " + file + " id mol type x y z d_phi i_phistate d_radius",
          "dump_modify d format float %.17g"};
}

}  // namespace

TEST(FromLammps, DumpAtTheStartGivesTheSameElements) {
  Fixture fx = prepare("roundtrip.toml", kScenario, true);
  const std::string dump = fx.dir + "/roundtrip.dump";
  run_lammps(fx, 0, false, dump_commands(dump, 1));
  if (rank() != 0) return;
  const auto back = from_dump(fx, dump, 0);
  const ElementStore &a = fx.sim->engine().elements, &b = back->engine().elements;
  ASSERT_EQ(a.slots(), b.slots());
  ASSERT_EQ(back->engine().cells.size(), fx.sim->engine().cells.size());
  std::size_t ramping = 0;
  for (Slot i = 0; i < a.slots(); ++i) {  // both in id order
    ASSERT_EQ(a.id[i], b.id[i]);
    EXPECT_EQ(a.position[i], b.position[i]) << "element " << a.id[i];  // %.17g round-trips doubles
    EXPECT_EQ(a.cell[i], b.cell[i]);
    EXPECT_EQ(a.type[i], b.type[i]);
    EXPECT_EQ(a.kind[i], b.kind[i]);
    EXPECT_EQ(a.radius[i], b.radius[i]);
    EXPECT_DOUBLE_EQ(a.drag[i], b.drag[i]);
    EXPECT_EQ(a.phi[i], b.phi[i]);
    EXPECT_EQ(a.phi_state[i], b.phi_state[i]);
    ramping += b.phi_state[i] != PhiState::Steady;
    if (b.phi_state[i] == PhiState::Polymerizing) {
      EXPECT_EQ(b.ramp_to[i], std::max(1.0, b.phi[i]));
    }
    if (b.phi_state[i] == PhiState::Depolymerizing) {
      EXPECT_EQ(b.ramp_to[i], b.phi[i] > 1.0 ? 1.0 : 0.0);
    }
  }
  EXPECT_GT(ramping, 40u);
  EXPECT_EQ(b.next_id(), a.next_id());
  for (CellId c = 0; c < fx.sim->engine().cells.size(); ++c)
    EXPECT_EQ(back->engine().cells[c].elements, fx.sim->engine().cells[c].elements);
}

TEST(FromLammps, ThermalRunContinuesNatively) {
  Fixture fx = prepare("continue.toml", kThermal, false);
  const std::string dump = fx.dir + "/continue.dump";
  const int steps = 200;
  run_lammps(fx, steps, true, dump_commands(dump, 100));
  if (rank() != 0) return;
  const auto back = from_dump(fx, dump, {});  // the last snapshot: step 200
  Engine& e = fx.sim->engine();
  e.run(steps);
  const double r_eq = fx.sim->scaled()[0].r_eq;
  const ElementStore &a = e.elements, &b = back->engine().elements;
  ASSERT_EQ(a.slots(), b.slots());
  std::vector<Vec3> native(a.slots());  // by id: the engine reorders its slots as it runs
  for (Slot i = 0; i < a.slots(); ++i) native.at(a.id[i]) = a.position[i];
  double worst = 0.0;
  for (Slot i = 0; i < b.slots(); ++i) worst = std::max(worst, norm(native.at(b.id[i]) - b.position[i]));
  EXPECT_LT(worst, 1e-9 * r_eq);
  // The converted state starts a scenario as its [initial] checkpoint, and the run goes on.
  io::Checkpoint c;
  c.state = back->save_state();
  const std::string ckpt = fx.dir + "/continue.ckpt";
  io::write_file_atomic(ckpt, io::encode_checkpoint(c));
  Scenario next = io::load_scenario(fx.scenario).scenario;
  next.cells.clear();
  next.initial_checkpoint = "continue.ckpt";
  Simulation cont(next, io::decode_checkpoint(io::read_file(ckpt), ckpt).state);
  EXPECT_EQ(cont.engine().elements.live(), a.live());
  EXPECT_EQ(cont.engine().cells.alive_count(), 2u);
  cont.engine().run(10);
  EXPECT_EQ(cont.engine().elements.live(), a.live());
}

TEST(FromLammps, BadDumpsNameTheFileLineAndWhatWasExpected) {
  if (rank() != 0) return;
  const std::string head = "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n";
  const std::string atoms = "ITEM: ATOMS type mol id x y z extra\n1 1 2 0.5 0.5 0.5 9\n1 2 1 0.1 0.2 0.3 9\n";
  // Columns in any order, others ignored, no properties: steady SCEs; atoms sorted by id.
  const io::LammpsSnapshot ok = io::read_lammps_dump(head + atoms, "ok.dump");
  ASSERT_EQ(ok.atoms.size(), 2u);
  EXPECT_EQ(ok.timestep, 7u);
  EXPECT_EQ(ok.atoms[0].id, 1u);
  EXPECT_EQ(ok.atoms[0].mol, 2u);
  EXPECT_EQ(ok.atoms[0].x, (Vec3{0.1, 0.2, 0.3}));
  EXPECT_EQ(ok.atoms[1].phi, 1.0);
  auto message = [](const std::string& text, std::optional<std::uint64_t> ts = {}) {
    try {
      io::read_lammps_dump(text, "bad.dump", ts);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("hello\n"), "bad.dump:1: expected \"ITEM: TIMESTEP\" (a LAMMPS text dump)");
  EXPECT_EQ(message(head + "ITEM: ATOMS id type x y z\n"),
            "bad.dump:9: the dump has no column \"mol\" (dump custom ... id mol type x y z d_phi i_phistate d_radius)");
  EXPECT_EQ(message(head + "ITEM: ATOMS id mol type x y z\n1 1 1 0 0 zero\n"), "bad.dump:10: z: expected a number, got \"zero\"");
  EXPECT_EQ(message(head + "ITEM: ATOMS id mol type x y z\n1 1 1 0 0 0\n"), "bad.dump:10: the file ends where an atom was expected");
  EXPECT_EQ(message(head + "ITEM: ATOMS id mol type x y z\n1 1 1 0 0 0\n1 1 1 1 1 1\n"), "bad.dump: atom id 1 appears twice at timestep 7");
  EXPECT_EQ(message(head + "ITEM: ATOMS id mol type x y z d_phi i_phistate d_radius\n1 1 1 0 0 0 1 3 0\n2 1 1 1 1 1 1 0 0\n"),
            "bad.dump:10: expected finite d_phi >= 0, i_phistate 0, 1 or 2 and finite d_radius >= 0");
  EXPECT_EQ(message(head + atoms, 8), "bad.dump: no snapshot at timestep 8");
  EXPECT_EQ(message(""), "bad.dump: no snapshot (ITEM: TIMESTEP ...)");
}
