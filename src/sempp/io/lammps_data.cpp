#include "sempp/io/lammps_data.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "sempp/core/error.hpp"
#include "sempp/sim/guards.hpp"

namespace sempp::io {

std::string lammps_data(const Engine& e, const std::string& title, double pad) {
  const ElementStore& s = e.elements;
  const Box& box = e.config().box;
  Vec3 lo, hi;
  for (int a = 0; a < 3; ++a) lo[a] = std::numeric_limits<double>::infinity(), hi[a] = -lo[a];
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i))
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], s.position[i][a]), hi[a] = std::max(hi[a], s.position[i][a]);
  for (int a = 0; a < 3; ++a) {
    if (a < box.dim && box.periodic(a)) {
      lo[a] = box.lo[a], hi[a] = box.hi[a];
    } else {
      if (s.live() == 0) lo[a] = hi[a] = 0.0;
      lo[a] -= pad, hi[a] += pad;
    }
  }
  int types = 1;
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i)) types = std::max(types, static_cast<int>(s.type[i]) + 1);
  std::ostringstream out;
  out.precision(17);
  out << title << "\n\n" << s.live() << " atoms\n" << types << " atom types\n\n";
  const char* axis[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) out << lo[a] << ' ' << hi[a] << ' ' << axis[a] << "lo " << axis[a] << "hi\n";
  out << "\nAtoms # molecular\n\n";
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i))
      out << s.id[i] + 1 << ' ' << s.cell[i] + 1 << ' ' << s.type[i] + 1 << ' ' << s.position[i].x << ' '
          << s.position[i].y << ' ' << s.position[i].z << '\n';
  out << "\nProperties\n\n";
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i))
      out << s.id[i] + 1 << ' ' << s.phi[i] << ' ' << static_cast<int>(s.phi_state[i]) << ' '
          << (s.kind[i] == ElementKind::Nucleus ? s.radius[i] : 0.0) << ' ' << s.ramp_from[i] << ' ' << s.ramp_to[i] << ' '
          << s.ramp_start[i] - e.time() << ' ' << s.ramp_duration[i] << '\n';  // ramp start on the LAMMPS clock
  return out.str();
}

namespace {

// Lines of a text, with 1-based numbers, for messages "FILE:LINE: ...".
class Lines {
 public:
  Lines(const std::string& text, const std::string& path) : text_(text), path_(path) {}
  bool next(std::string_view& line) {
    if (at_ >= text_.size()) return false;
    const std::size_t end = std::min(text_.find('\n', at_), text_.size());
    line = std::string_view(text_).substr(at_, end - at_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    at_ = end + 1;
    ++number_;
    return true;
  }
  std::string_view expect(const char* what) {
    std::string_view line;
    if (!next(line)) throw fail(std::string("the file ends where ") + what + " was expected");
    return line;
  }
  InputError fail(const std::string& why) const {
    return InputError(path_ + ":" + std::to_string(number_) + ": " + why);
  }

 private:
  const std::string& text_;
  const std::string& path_;
  std::size_t at_ = 0, number_ = 0;
};

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> w;
  for (std::size_t i = 0; i < line.size();) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) w.push_back(line.substr(i, j - i));
    i = j;
  }
  return w;
}

template <class T>
T number(std::string_view word, const Lines& lines, const std::string& what) {
  T v{};
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  if (ec != std::errc() || end != word.data() + word.size())
    throw lines.fail(what + ": expected a number, got \"" + std::string(word) + "\"");
  return v;
}

}  // namespace

LammpsSnapshot read_lammps_dump(const std::string& text, const std::string& path, std::optional<std::uint64_t> timestep) {
  Lines lines(text, path);
  std::optional<LammpsSnapshot> found;
  std::string_view line;
  std::uint64_t seen = 0;
  while (lines.next(line)) {
    if (words(line).empty()) continue;
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) throw lines.fail("expected \"ITEM: TIMESTEP\" (a LAMMPS text dump)");
    const auto ts = words(lines.expect("the timestep"));
    if (ts.size() != 1) throw lines.fail("expected the timestep alone on its line");
    LammpsSnapshot snap;
    snap.timestep = number<std::uint64_t>(ts[0], lines, "timestep");
    if (lines.expect("ITEM: NUMBER OF ATOMS").rfind("ITEM: NUMBER OF ATOMS", 0) != 0) throw lines.fail("expected \"ITEM: NUMBER OF ATOMS\"");
    const auto nw = words(lines.expect("the number of atoms"));
    if (nw.size() != 1) throw lines.fail("expected the number of atoms alone on its line");
    const auto n = number<std::uint64_t>(nw[0], lines, "number of atoms");
    if (n > text.size()) throw lines.fail("more atoms than the file has bytes");
    if (lines.expect("ITEM: BOX BOUNDS").rfind("ITEM: BOX BOUNDS", 0) != 0) throw lines.fail("expected \"ITEM: BOX BOUNDS\"");
    for (int a = 0; a < 3; ++a) lines.expect("the box bounds");
    const std::string_view header = lines.expect("ITEM: ATOMS");
    if (header.rfind("ITEM: ATOMS", 0) != 0) throw lines.fail("expected \"ITEM: ATOMS id mol type x y z ...\"");
    const auto names = words(header.substr(11));
    std::map<std::string_view, std::size_t> column;
    for (std::size_t k = 0; k < names.size(); ++k) column[names[k]] = k;
    for (const char* need : {"id", "mol", "type", "x", "y", "z"})
      if (!column.count(need))
        throw lines.fail(std::string("the dump has no column \"") + need + "\" (dump custom ... id mol type x y z d_phi i_phistate d_radius)");
    const bool props = column.count("d_phi") && column.count("i_phistate") && column.count("d_radius");
    const bool keep = !timestep || *timestep == snap.timestep;
    if (keep) snap.atoms.reserve(n);
    for (std::uint64_t k = 0; k < n; ++k) {
      const auto w = words(lines.expect("an atom"));
      if (!keep) continue;
      if (w.size() != names.size()) throw lines.fail("expected " + std::to_string(names.size()) + " columns, got " + std::to_string(w.size()));
      auto col = [&](const char* name) { return w[column.at(name)]; };
      LammpsAtom atom;
      atom.id = number<std::uint64_t>(col("id"), lines, "id");
      atom.mol = number<std::uint64_t>(col("mol"), lines, "mol");
      atom.type = number<int>(col("type"), lines, "type");
      atom.x = {number<double>(col("x"), lines, "x"), number<double>(col("y"), lines, "y"), number<double>(col("z"), lines, "z")};
      if (atom.id == 0 || atom.mol == 0 || atom.type <= 0) throw lines.fail("id, mol and type must be >= 1");
      if (props) {
        atom.phi = number<double>(col("d_phi"), lines, "d_phi");
        atom.phi_state = number<int>(col("i_phistate"), lines, "i_phistate");
        atom.radius = number<double>(col("d_radius"), lines, "d_radius");
        if (!(std::isfinite(atom.phi) && atom.phi >= 0.0) || atom.phi_state < 0 || atom.phi_state > 2 ||
            !(std::isfinite(atom.radius) && atom.radius >= 0.0))
          throw lines.fail("expected finite d_phi >= 0, i_phistate 0, 1 or 2 and finite d_radius >= 0");
      }
      for (int a = 0; a < 3; ++a)
        if (!std::isfinite(atom.x[a])) throw lines.fail("atom " + std::to_string(atom.id) + " has a non-finite position");
      snap.atoms.push_back(atom);
    }
    ++seen;
    if (keep) found = std::move(snap);
    if (keep && timestep) break;
  }
  if (!found)
    throw InputError(path + ": " + (seen == 0 ? std::string("no snapshot (ITEM: TIMESTEP ...)") : "no snapshot at timestep " + std::to_string(*timestep)));
  std::sort(found->atoms.begin(), found->atoms.end(), [](const LammpsAtom& a, const LammpsAtom& b) { return a.id < b.id; });
  for (std::size_t k = 1; k < found->atoms.size(); ++k)
    if (found->atoms[k].id == found->atoms[k - 1].id)
      throw InputError(path + ": atom id " + std::to_string(found->atoms[k].id) + " appears twice at timestep " + std::to_string(found->timestep));
  return *found;
}

std::unique_ptr<Simulation> simulation_from_lammps(const Scenario& scenario, const LammpsSnapshot& snapshot,
                                                   const std::string& path) {
  Scenario empty = scenario;  // the laws and types, without the scenario's own initial state
  empty.cells.clear();
  empty.lattices.clear();
  empty.initial_checkpoint.reset();
  auto simulation = std::make_unique<Simulation>(std::move(empty));
  Simulation& sim = *simulation;
  Engine& e = sim.engine();
  const Scenario& sc = sim.scenario();
  const Box& box = e.config().box;
  auto where = [&](const LammpsAtom& a) { return path + ": atom " + std::to_string(a.id) + " (timestep " + std::to_string(snapshot.timestep) + "): "; };
  std::map<std::uint64_t, int> cell_type;  // molecule -> type, checked to be one per molecule
  for (const LammpsAtom& a : snapshot.atoms) {
    if (a.type > static_cast<int>(sc.types.size()))
      throw InputError(where(a) + "type " + std::to_string(a.type) + ", but the scenario has " + std::to_string(sc.types.size()) + " cell types");
    const auto [it, fresh] = cell_type.emplace(a.mol, a.type);
    if (!fresh && it->second != a.type)
      throw InputError(where(a) + "type " + std::to_string(a.type) + " in molecule " + std::to_string(a.mol) + ", whose other atoms have type " + std::to_string(it->second));
    for (int d = box.dim; d < 3; ++d)
      if (a.x[d] != 0.0) throw InputError(where(a) + "the scenario is " + std::to_string(box.dim) + "D, the atom has " + "xyz"[d] + " = " + format_double(a.x[d]));
    for (int d = 0; d < box.dim; ++d)
      if (box.periodic(d) && (a.x[d] < box.lo[d] || a.x[d] > box.hi[d]))
        throw InputError(where(a) + std::string(1, "xyz"[d]) + " = " + format_double(a.x[d]) + " m is outside the scenario's periodic box");
  }
  const std::uint64_t cells = cell_type.empty() ? 0 : cell_type.rbegin()->first;
  // Molecules without atoms become dead cells: a few are a colony's history, billions a mistake.
  if (cells > 16 * snapshot.atoms.size() + 16 || cells > std::numeric_limits<CellId>::max())
    throw InputError(path + ": molecule ids up to " + std::to_string(cells) + " for " + std::to_string(snapshot.atoms.size()) +
                     " atoms (each molecule id is a cell id): renumber the molecules");
  for (std::uint64_t m = 1; m <= cells; ++m) {
    const auto it = cell_type.find(m);
    e.add_cell(static_cast<std::uint16_t>(it == cell_type.end() ? 0 : it->second - 1));
  }
  ElementStore& s = e.elements;
  for (const LammpsAtom& a : snapshot.atoms) {
    const int t = a.type - 1;
    ElementInit init;
    init.position = a.x;
    init.cell = static_cast<CellId>(a.mol - 1);
    init.kind = a.radius > 0.0 ? ElementKind::Nucleus : ElementKind::Sce;
    init.radius = a.radius;
    init.drag = sim.scaled()[t].eta * (a.radius > 0.0 ? sc.types[t].nucleus_drag : 1.0);
    init.phi = a.phi;
    const Slot i = e.add_element(init);
    s.id[i] = static_cast<ElementId>(a.id - 1);
    if (a.phi_state != 0) {
      const bool up = a.phi_state == 1;
      const double to = up ? std::max(1.0, a.phi) : (a.phi > 1.0 ? 1.0 : 0.0);
      s.start_ramp(i, up ? PhiState::Polymerizing : PhiState::Depolymerizing, to, e.time(), 1.0);  // ramps on from phi
    }
  }
  s.restore_counters(snapshot.atoms.empty() ? 0 : static_cast<ElementId>(snapshot.atoms.back().id));
  for (std::uint64_t m = 1; m <= cells; ++m)
    if (e.cells.rows[m - 1].elements == 0) e.cells.rows[m - 1].alive = false;
  if (const std::string why = invalid_state(s, e.cells, sc.types.size()); !why.empty())
    throw InputError(path + " (timestep " + std::to_string(snapshot.timestep) + "): " + why);
  return simulation;
}

}  // namespace sempp::io
