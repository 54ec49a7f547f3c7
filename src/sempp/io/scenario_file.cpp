#include "sempp/io/scenario_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "sempp/core/error.hpp"
#include "sempp/io/ensemble.hpp"
#include "sempp/io/units.hpp"
#include "sempp/potentials/pair_table.hpp"
#include "sempp/sim/process.hpp"
#include "sempp/sim/schema.hpp"

namespace sempp::io {

namespace {

std::string location(const std::string& name, const toml::source_region& src) {
  if (src.path && src.path->starts_with("--set ")) return *src.path;  // an override, not a line of the file
  if (src.begin.line == 0) return name;
  return name + ":" + std::to_string(src.begin.line) + ":" + std::to_string(src.begin.column);
}

void insert_param(toml::table& t, const std::string& key, const ParamValue& v) {
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<std::string>>) {
          toml::array a;
          for (const auto& e : x) a.push_back(e);
          t.insert_or_assign(key, std::move(a));
        } else {
          t.insert_or_assign(key, x);
        }
      },
      v);
}

// ---------------------------------------------------------------- validation against the schema

class Resolver {
 public:
  Resolver(const Schema& schema, std::string name) : schema_(schema), name_(std::move(name)) {}

  toml::table resolve_root(const toml::table& in) { return resolve_fixed(in, "", ""); }

  // Throws "FILE:LINE:COL: key.path: message", at the key or else at the nearest enclosing table.
  [[noreturn]] void fail(const std::string& shown, const std::string& message) const {
    std::string at = name_;
    for (std::string p = shown; !p.empty();) {
      if (auto it = where_.find(p); it != where_.end() && it->second.begin.line > 0) {
        at = location(name_, it->second);
        break;
      }
      const std::size_t cut = p.find_last_of(".[");
      p = cut == std::string::npos ? "" : p.substr(0, cut);
    }
    throw InputError(at + ": " + shown + ": " + message);
  }

 private:
  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

  [[noreturn]] void unknown(const std::string& pattern, const std::string& key, const std::string& shown) const {
    const std::string guess = closest_name(key, schema_.children(pattern));
    fail(shown, "unknown key" + (guess.empty() ? std::string() : "; did you mean \"" + guess + "\"?"));
  }

  toml::table resolve_fixed(const toml::table& in, const std::string& pattern, const std::string& shown_prefix) {
    toml::table out;
    for (auto&& [k, node] : in) {
      const std::string key(k.str());
      const std::string full = join(pattern, key), shown = join(shown_prefix, key);
      where_[shown] = node.source();
      const TableSpec* ts = schema_.table(full);
      if (node.is_table()) {
        if (!ts) {
          if (schema_.key(full)) fail(shown, "expected " + describe_kind(schema_.key(full)->kind) + ", got a table");
          unknown(pattern, key, shown);
        }
        if (ts->kind == TableSpec::Kind::Array) fail(shown, "expected an array of tables: write [[" + full + "]]");
        if (ts->kind == TableSpec::Kind::Named) {
          toml::table named;
          for (auto&& [nk, sub] : *node.as_table()) {
            const std::string sub_shown = shown + "." + std::string(nk.str());
            where_[sub_shown] = sub.source();
            if (!sub.is_table()) fail(sub_shown, "expected a table [" + full + "." + std::string(nk.str()) + "]");
            named.insert(nk, resolve_fixed(*sub.as_table(), full + ".*", sub_shown));
          }
          out.insert(k, std::move(named));
        } else {
          out.insert(k, resolve_fixed(*node.as_table(), full, shown));
        }
      } else if (ts && ts->kind == TableSpec::Kind::Array) {
        if (!node.is_array_of_tables()) fail(shown, "expected an array of tables: write [[" + full + "]] blocks");
        toml::array arr;
        std::size_t index = 0;
        for (auto&& elem : *node.as_array()) {
          const std::string elem_shown = shown + "[" + std::to_string(index++) + "]";
          where_[elem_shown] = elem.source();
          arr.push_back(resolve_fixed(*elem.as_table(), full + "[]", elem_shown));
        }
        out.insert(k, std::move(arr));
      } else if (ts) {
        fail(shown, "expected a table [" + full + "]");
      } else if (const KeySpec* ks = schema_.key(full)) {
        insert_value(out, key, *ks, node, shown);
      } else {
        unknown(pattern, key, shown);
      }
    }
    // Required keys, defaults, and absent fixed sub-tables with defaults.
    const std::string prefix = pattern.empty() ? "" : pattern + ".";
    for (const KeySpec& ks : schema_.keys) {
      if (ks.path.rfind(prefix, 0) != 0) continue;
      const std::string rest = ks.path.substr(prefix.size());
      if (rest.find('.') != std::string::npos || out.contains(rest)) continue;
      if (ks.required) fail(join(shown_prefix, rest), "missing required key (" + ks.doc + ")");
      if (ks.default_value) insert_param(out, rest, *ks.default_value);
    }
    for (const TableSpec& ts : schema_.tables) {
      if (ts.kind != TableSpec::Kind::Fixed || ts.path.rfind(prefix, 0) != 0) continue;
      const std::string rest = ts.path.substr(prefix.size());
      if (rest.find('.') != std::string::npos || out.contains(rest)) continue;
      toml::table filled = resolve_fixed(toml::table{}, ts.path, join(shown_prefix, rest));
      if (!filled.empty()) out.insert(rest, std::move(filled));
    }
    return out;
  }

  double number(const KeySpec& ks, const toml::node& node, const std::string& shown) {
    double v = 0.0;
    if (auto i = node.as_integer()) v = static_cast<double>(i->get());
    else if (auto d = node.as_floating_point()) v = d->get();
    else if (auto s = node.as_string()) {
      try {
        v = units::parse(s->get(), ks.unit);
      } catch (const InputError& e) {
        fail(shown, e.what());
      }
    } else fail(shown, "expected a number" + (ks.unit.empty() ? std::string() : " in " + ks.unit));
    if (!std::isfinite(v)) fail(shown, "expected a finite number");
    check_range(ks, v, shown);
    return v;
  }

  void check_range(const KeySpec& ks, double v, const std::string& shown) const {
    const bool low = ks.min_exclusive ? !(v > ks.min) : !(v >= ks.min);
    const bool high = ks.max_exclusive ? !(v < ks.max) : !(v <= ks.max);
    if (low || high) fail(shown, "must be " + describe_range(ks) + " (got " + format_double(v) + ")");
  }

  std::string string(const KeySpec& ks, const toml::node& node, const std::string& shown) const {
    auto s = node.as_string();
    if (!s) fail(shown, "expected a string");
    const std::string v = s->get();
    if (!ks.choices.empty() && std::find(ks.choices.begin(), ks.choices.end(), v) == ks.choices.end()) {
      const std::string guess = closest_name(v, ks.choices);
      fail(shown, "\"" + v + "\" is not " + describe_range(ks) + (guess.empty() ? "" : "; did you mean \"" + guess + "\"?"));
    }
    return v;
  }

  void insert_value(toml::table& out, const std::string& key, const KeySpec& ks, const toml::node& node,
                    const std::string& shown) {
    switch (ks.kind) {
      case ValueKind::Boolean:
        if (!node.is_boolean()) fail(shown, "expected true or false");
        out.insert(key, node.as_boolean()->get());
        return;
      case ValueKind::Integer: {
        auto i = node.as_integer();
        if (!i) fail(shown, "expected an integer");
        check_range(ks, static_cast<double>(i->get()), shown);
        out.insert(key, i->get());
        return;
      }
      case ValueKind::Number:
        out.insert(key, number(ks, node, shown));
        return;
      case ValueKind::String:
        out.insert(key, string(ks, node, shown));
        return;
      case ValueKind::Numbers:
      case ValueKind::Strings: {
        auto arr = node.as_array();
        if (!arr) fail(shown, "expected an array (" + describe_kind(ks.kind) + ")");
        toml::array values;
        std::size_t index = 0;
        for (auto&& elem : *arr) {
          const std::string es = shown + "[" + std::to_string(index++) + "]";
          where_[es] = elem.source();
          if (ks.kind == ValueKind::Numbers) values.push_back(number(ks, elem, es));
          else values.push_back(string(ks, elem, es));
        }
        out.insert(key, std::move(values));
        return;
      }
    }
  }

  const Schema& schema_;
  std::string name_;
  std::map<std::string, toml::source_region> where_;

  friend LoadedScenario sempp::io::resolve_scenario(const toml::table&, const std::string&);
};

}  // namespace
}  // namespace sempp::io

namespace sempp::io {

toml::table parse_toml(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(location(name, e.source()) + ": TOML syntax error: " + std::string(e.description()));
  }
}

toml::table read_toml_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": a directory, not a scenario file (give the .toml file; a run's resolved scenario is DIR/scenario.toml)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_toml(text.str(), path);
}

void apply_override(toml::table& root, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected KEY.PATH=VALUE");
  const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t at = 0; at <= path.size();) {
    const std::size_t dot = std::min(path.find('.', at), path.size());
    parts.push_back(path.substr(at, dot - at));
    at = dot + 1;
  }
  // The value as TOML (numbers, strings in quotes, arrays, booleans); a bare word is a string.
  // Its source is the override, so that errors about it name the --set, not a line of the file.
  const std::string source = "--set " + assignment;
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text, source);
  } catch (const toml::parse_error&) {
    std::ostringstream word;
    word << toml::table{{"v", text}};
    parsed = toml::parse(word.str(), source);
  }
  toml::table* t = &root;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    const std::string& part = parts[k];
    toml::node* node = t->get(part);
    if (!node) {
      t->insert(part, toml::table{});
      node = t->get(part);
    }
    if (auto* arr = node->as_array()) {
      const std::string& sel = parts[++k];
      if (k + 1 >= parts.size()) throw InputError("--set " + path + ": a key is missing after \"" + sel + "\"");
      toml::table* found = nullptr;
      char* end = nullptr;
      const unsigned long index = std::strtoul(sel.c_str(), &end, 10);
      if (!sel.empty() && *end == '\0') {
        if (index < arr->size() && (*arr)[index].is_table()) found = (*arr)[index].as_table();
      } else {
        for (auto&& elem : *arr)
          if (auto* et = elem.as_table(); et && (*et)["name"].value<std::string>() == sel) found = et;
      }
      if (!found) {
        std::string names;
        std::size_t i = 0;
        for (auto&& elem : *arr) {
          auto* et = elem.as_table();
          names += (names.empty() ? "" : ", ") + (et ? (*et)["name"].value_or(std::to_string(i)) : std::to_string(i));
          ++i;
        }
        throw InputError("--set " + path + ": no entry \"" + sel + "\" in " + part + " (entries: " + names + ")");
      }
      t = found;
    } else if (auto* sub = node->as_table()) {
      t = sub;
    } else {
      throw InputError("--set " + path + ": \"" + part + "\" is a value, not a table");
    }
  }
  // Moved, not copied: a copied node loses its source.
  parsed.get("v")->visit([&](auto&& value) { t->insert_or_assign(parts.back(), std::move(value)); });
}

namespace {

double num(const toml::table& t, const char* k) { return t[k].value<double>().value(); }
std::optional<double> opt_num(const toml::table& t, const char* k) { return t[k].value<double>(); }
std::string str(const toml::table& t, const char* k) { return t[k].value<std::string>().value_or(""); }
std::vector<double> nums(const toml::table& t, const char* k) {
  std::vector<double> v;
  if (auto* a = t[k].as_array())
    for (auto&& e : *a) v.push_back(e.value<double>().value());
  return v;
}
std::vector<std::string> strs(const toml::table& t, const char* k) {
  std::vector<std::string> v;
  if (auto* a = t[k].as_array())
    for (auto&& e : *a) v.push_back(e.value<std::string>().value());
  return v;
}
Vec3 vec(const std::vector<double>& v) {
  Vec3 out;
  for (std::size_t a = 0; a < v.size() && a < 3; ++a) out[static_cast<int>(a)] = v[a];
  return out;
}

ParamValue param_of(const toml::node& n) {
  if (auto b = n.as_boolean()) return b->get();
  if (auto i = n.as_integer()) return i->get();
  if (auto d = n.as_floating_point()) return d->get();
  if (auto s = n.as_string()) return s->get();
  std::vector<double> dv;
  std::vector<std::string> sv;
  if (auto* a = n.as_array())
    for (auto&& e : *a) {
      if (auto s = e.as_string()) sv.push_back(s->get());
      else dv.push_back(e.value<double>().value_or(0.0));
    }
  if (!sv.empty()) return sv;
  return dv;
}

CellShape shape_of(const std::string& s) {
  return s == "grow" ? CellShape::Grow : s == "element" ? CellShape::Element : CellShape::Ball;
}

}  // namespace

LoadedScenario resolve_scenario(const toml::table& input, const std::string& name) {
  Resolver r(scenario_schema(), name);
  LoadedScenario out;
  out.resolved = r.resolve_root(input);
  toml::table& R = out.resolved;
  Scenario& sc = out.scenario;

  // system
  const toml::table& sys = *R["system"].as_table();
  const int d = static_cast<int>(sys["dimension"].value<std::int64_t>().value());
  sc.system.dimension = d;
  sc.system.box.dim = d;
  const auto boundary = strs(sys, "boundary");
  if (!boundary.empty() && static_cast<int>(boundary.size()) != d)
    r.fail("system.boundary", "needs " + std::to_string(d) + " entries, one per axis (got " + std::to_string(boundary.size()) + ")");
  bool any_periodic = false;
  for (int a = 0; a < d && a < static_cast<int>(boundary.size()); ++a) {
    sc.system.box.boundary[a] = boundary[a] == "periodic" ? Boundary::Periodic : Boundary::Open;
    any_periodic = any_periodic || boundary[a] == "periodic";
  }
  for (const char* key : {"box_lo", "box_hi"}) {
    const auto v = nums(sys, key);
    if (v.empty() && any_periodic) r.fail(std::string("system.") + key, "required when an axis is periodic");
    if (!v.empty() && static_cast<int>(v.size()) != d)
      r.fail(std::string("system.") + key, "needs " + std::to_string(d) + " values, one per axis");
  }
  sc.system.box.lo = vec(nums(sys, "box_lo"));
  sc.system.box.hi = vec(nums(sys, "box_hi"));
  if (!nums(sys, "box_lo").empty() && !nums(sys, "box_hi").empty())
    for (int a = 0; a < d; ++a)
      if (!(sc.system.box.hi[a] > sc.system.box.lo[a])) r.fail("system.box_hi", "must exceed system.box_lo on every axis");
  const toml::table* sys_in = input["system"].as_table();
  if (sys_in && sys_in->contains("temperature") && sys_in->contains("diffusion"))
    r.fail("system.diffusion", "give either system.temperature or system.diffusion, not both");
  if (auto D = opt_num(sys, "diffusion")) sc.system.noise.diffusion = *D;
  else sc.system.noise.temperature = num(sys, "temperature");
  sc.system.seed = static_cast<std::uint64_t>(sys["seed"].value<std::int64_t>().value());
  sc.system.skin = num(sys, "skin");
  sc.system.max_step_displacement = num(sys, "max_step_displacement");

  // cell types, in alphabetical order of their names (TOML tables are unordered)
  toml::table* types = R["cell_types"].as_table();
  if (!types || types->empty()) r.fail("cell_types", "at least one cell type [cell_types.NAME] is required");
  if (types->size() > static_cast<std::size_t>(PairTable::kMaxTypes))
    r.fail("cell_types", "at most " + std::to_string(PairTable::kMaxTypes) + " cell types are supported");
  for (auto&& [k, node] : *types) {
    toml::table& t = *node.as_table();
    CellTypeDef ct;
    ct.name = std::string(k.str());
    const std::string at = "cell_types." + ct.name;
    ct.radius = num(t, "radius"), ct.elements = static_cast<int>(t["elements"].value<std::int64_t>().value());
    ct.stiffness = num(t, "stiffness"), ct.viscosity = num(t, "viscosity"), ct.rho = num(t, "rho");
    ct.alpha = num(t, "alpha"), ct.lambda = num(t, "lambda"), ct.inter_strength = num(t, "inter_strength");
    if (!t.contains("inter_alpha")) t.insert("inter_alpha", ct.alpha);
    ct.inter_alpha = num(t, "inter_alpha");
    ct.cutoff = num(t, "cutoff"), ct.nucleus_drag = num(t, "nucleus_drag"), ct.nucleus_r_min = num(t, "nucleus_r_min");
    ct.nucleus_strength = num(t, "nucleus_strength");
    const double alpha_max = 2.0 * std::exp(ct.rho);
    if (ct.alpha >= alpha_max) r.fail(at + ".alpha", "must be < 2 e^rho = " + format_double(alpha_max) + " for rho = " + format_double(ct.rho));
    if (ct.inter_alpha >= alpha_max) r.fail(at + ".inter_alpha", "must be < 2 e^rho = " + format_double(alpha_max));
    const double n13 = std::cbrt(static_cast<double>(ct.elements));
    if (ct.lambda >= n13) r.fail(at + ".lambda", "must be < N^(1/3) = " + format_double(n13) + " so that kappa > 0");
    sc.types.push_back(ct);
  }
  std::vector<std::string> type_names;
  for (const auto& t : sc.types) type_names.push_back(t.name);
  auto type_of = [&](const toml::table& t, const std::string& at) {
    std::string n = str(t, "type");
    if (n.empty()) {
      if (sc.types.size() > 1) r.fail(at + ".type", "required: there is more than one cell type");
      return sc.types.front().name;
    }
    if (sc.type_index(n) < 0) {
      const std::string guess = closest_name(n, type_names);
      r.fail(at + ".type", "no cell type \"" + n + "\"" + (guess.empty() ? "" : "; did you mean \"" + guess + "\"?"));
    }
    return n;
  };

  if (auto* arr = R["heterotypic"].as_array()) {
    std::size_t i = 0;
    for (auto&& node : *arr) {
      const toml::table& h = *node.as_table();
      const std::string at = "heterotypic[" + std::to_string(i++) + "]";
      const auto names = strs(h, "types");
      if (names.size() != 2 || names[0] == names[1]) r.fail(at + ".types", "needs two different cell type names");
      for (const auto& n : names)
        if (sc.type_index(n) < 0) r.fail(at + ".types", "no cell type \"" + n + "\"");
      sc.heterotypic.push_back({names[0], names[1], num(h, "strength"), opt_num(h, "alpha")});
    }
  }

  auto check_len = [&](const std::vector<double>& v, const std::string& at) {
    if (static_cast<int>(v.size()) != d) r.fail(at, "needs " + std::to_string(d) + " values, one per axis (got " + std::to_string(v.size()) + ")");
  };
  if (auto* walls = R["walls"].as_table())
    for (auto&& [k, node] : *walls) {
      const toml::table& w = *node.as_table();
      WallDef wd;
      wd.name = std::string(k.str());
      const std::string at = "walls." + wd.name;
      wd.axis = str(w, "axis")[0] - 'x';
      if (wd.axis >= d) r.fail(at + ".axis", "axis " + str(w, "axis") + " does not exist in " + std::to_string(d) + "D");
      wd.cylinder = str(w, "shape") == "cylinder";
      // A plane needs position and side; a cylinder needs center and radius (and a 3D system).
      auto need = [&](const char* key) {
        if (!w.contains(key)) r.fail(at + "." + key, std::string("required for a ") + (wd.cylinder ? "cylinder" : "plane") + " wall");
      };
      auto unused = [&](const char* key) {
        if (w.contains(key)) r.fail(at + "." + key, std::string("not used by a ") + (wd.cylinder ? "cylinder" : "plane") + " wall");
      };
      if (wd.cylinder) {
        need("center"), need("radius"), unused("position"), unused("side");
        if (d != 3) r.fail(at + ".shape", "a cylinder wall needs a 3D system");
        if (w.contains("center")) check_len(nums(w, "center"), at + ".center");
        wd.center = vec(nums(w, "center"));
        wd.radius = opt_num(w, "radius").value_or(0.0);
      } else {
        need("position"), need("side"), unused("center"), unused("radius");
        wd.position = opt_num(w, "position").value_or(0.0);
        wd.side = str(w, "side") == "below" ? -1 : 1;
      }
      wd.form = str(w, "form") == "paper" ? potentials::Lj93Form::Paper : potentials::Lj93Form::Lammps;
      wd.epsilon = num(w, "epsilon"), wd.sigma = num(w, "sigma"), wd.cutoff = num(w, "cutoff");
      wd.type = w.contains("type") ? type_of(w, at) : sc.types.front().name;
      sc.walls.push_back(wd);
    }

  if (auto* cons = R["constraints"].as_table())
    for (auto&& [k, node] : *cons) {
      const toml::table& c = *node.as_table();
      ConstraintDef cd;
      cd.name = std::string(k.str());
      const std::string at = "constraints." + cd.name;
      cd.axis = str(c, "axis")[0] - 'x';
      if (cd.axis >= d) r.fail(at + ".axis", "axis " + str(c, "axis") + " does not exist in " + std::to_string(d) + "D");
      cd.min = num(c, "min"), cd.max = num(c, "max");
      if (!(cd.max >= cd.min)) r.fail(at + ".max", "must be >= min");
      for (double id : nums(c, "cells")) {
        if (id < 0 || id != std::floor(id)) r.fail(at + ".cells", "needs cell ids (integers >= 0)");
        cd.cells.push_back(static_cast<CellId>(id));
      }
      sc.constraints.push_back(cd);
    }

  if (auto* arr = R["cells"].as_array()) {
    std::size_t i = 0;
    for (auto&& node : *arr) {
      const toml::table& c = *node.as_table();
      const std::string at = "cells[" + std::to_string(i++) + "]";
      CellDef cd;
      cd.type = type_of(c, at);
      check_len(nums(c, "center"), at + ".center");
      cd.center = vec(nums(c, "center"));
      cd.shape = shape_of(str(c, "shape"));
      if (auto n = c["elements"].value<std::int64_t>()) cd.elements = static_cast<int>(*n);
      cd.spacing = num(c, "spacing"), cd.jitter = num(c, "jitter");
      sc.cells.push_back(cd);
    }
  }
  if (auto* arr = R["lattices"].as_array()) {
    std::size_t i = 0;
    for (auto&& node : *arr) {
      const toml::table& l = *node.as_table();
      const std::string at = "lattices[" + std::to_string(i++) + "]";
      LatticeDef ld;
      ld.type = type_of(l, at);
      ld.kind = str(l, "kind");
      const bool planar = ld.kind == "hexagonal" || ld.kind == "square";
      if (planar != (d == 2)) r.fail(at + ".kind", "\"" + ld.kind + "\" is a " + (planar ? "2D" : "3D") + " lattice");
      const auto count = nums(l, "count");
      check_len(count, at + ".count");
      for (int a = 0; a < d; ++a) {
        if (count[a] < 1 || count[a] != std::floor(count[a])) r.fail(at + ".count", "needs positive integers");
        ld.count[a] = static_cast<int>(count[a]);
      }
      ld.spacing = num(l, "spacing");
      if (l.contains("origin")) check_len(nums(l, "origin"), at + ".origin");
      ld.origin = vec(nums(l, "origin"));
      ld.jitter = num(l, "jitter");
      ld.shape = shape_of(str(l, "shape"));
      if (auto n = l["elements"].value<std::int64_t>()) ld.elements = static_cast<int>(*n);
      ld.element_spacing = num(l, "element_spacing"), ld.element_jitter = num(l, "element_jitter");
      sc.lattices.push_back(ld);
    }
  }
  if (auto* init = R["initial"].as_table())
    if (init->contains("checkpoint")) sc.initial_checkpoint = str(*init, "checkpoint");

  // stages
  auto* stages = R["stages"].as_array();
  if (!stages || stages->empty()) r.fail("stages", "at least one stage [[stages]] is required");
  std::set<std::string> stage_names;
  std::size_t i = 0;
  for (auto&& node : *stages) {
    toml::table& st = *node.as_table();
    const std::string at = "stages[" + std::to_string(i) + "]";
    if (!st.contains("name")) st.insert("name", "stage" + std::to_string(i));
    ++i;
    StageDef sd;
    sd.name = str(st, "name");
    if (!stage_names.insert(sd.name).second) r.fail(at + ".name", "another stage is already named \"" + sd.name + "\"");
    sd.duration = num(st, "duration"), sd.dt = num(st, "dt");
    if (sd.duration < 0.5 * sd.dt) r.fail(at + ".duration", "shorter than one time step dt = " + format_double(sd.dt) + " s");
    // Step counts are integers exact in a double (and far beyond any run that could end).
    if (sd.duration / sd.dt > kMaxStageSteps)
      r.fail(at + ".dt", "gives " + format_double(sd.duration / sd.dt) + " steps for the stage's " + format_double(sd.duration) +
                             " s, more than " + format_double(kMaxStageSteps) + ": dt is far too small (a unit missing?)");
    if (st.contains("walls")) {
      sd.walls = strs(st, "walls");
      for (const std::string& w : *sd.walls)
        if (std::none_of(sc.walls.begin(), sc.walls.end(), [&](const WallDef& x) { return x.name == w; }))
          r.fail(at + ".walls", "no wall named \"" + w + "\"");
    }
    sd.intra_cell_forces = st["intra_cell_forces"].value<bool>().value();
    sd.inter_cell_forces = st["inter_cell_forces"].value<bool>().value();
    sd.mechanics = st["mechanics"].value<bool>().value();
    sd.constraints = strs(st, "constraints");
    for (const std::string& c : sd.constraints)
      if (std::none_of(sc.constraints.begin(), sc.constraints.end(), [&](const ConstraintDef& x) { return x.name == c; }))
        r.fail(at + ".constraints", "no constraint named \"" + c + "\"");
    if (st.contains("temperature") && st.contains("diffusion"))
      r.fail(at + ".diffusion", "give either temperature or diffusion, not both");
    sd.noise.temperature = opt_num(st, "temperature");
    sd.noise.diffusion = opt_num(st, "diffusion");
    sd.processes = strs(st, "processes");
    sd.frame_interval = opt_num(st, "frame_interval");
    sd.observable_interval = opt_num(st, "observable_interval");
    sd.checkpoint_interval = opt_num(st, "checkpoint_interval");
    sc.stages.push_back(sd);
  }

  // A "grow" cell starts as one element, which only the growth process grows.
  const bool grows = std::any_of(sc.stages.begin(), sc.stages.end(), [](const StageDef& st) {
    return std::find(st.processes.begin(), st.processes.end(), "growth") != st.processes.end();
  });
  for (std::size_t k = 0; k < sc.cells.size() && !grows; ++k)
    if (sc.cells[k].shape == CellShape::Grow)
      r.fail("cells[" + std::to_string(k) + "].shape", "\"grow\" starts the cell as one element for the growth process to "
             "grow, and no stage runs \"growth\" (add it to a stage's processes, or use shape = \"ball\")");
  for (std::size_t k = 0; k < sc.lattices.size() && !grows; ++k)
    if (sc.lattices[k].shape == CellShape::Grow)
      r.fail("lattices[" + std::to_string(k) + "].shape", "\"grow\" starts each cell as one element for the growth process "
             "to grow, and no stage runs \"growth\" (add it to a stage's processes, or use shape = \"ball\")");

  const toml::table& o = *R["output"].as_table();
  sc.output.frames = o["frames"].value<bool>().value();
  sc.output.frame_interval = num(o, "frame_interval");
  sc.output.observable_interval = num(o, "observable_interval");
  sc.output.checkpoint_interval = num(o, "checkpoint_interval");

  // [ensemble] is for `sempp ensemble`; here only the form of its entries is checked.
  if (auto* ens = R["ensemble"].as_table()) {
    std::vector<Vary> vary;
    const auto entries = strs(*ens, "vary");
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const std::string at = "ensemble.vary[" + std::to_string(k) + "]";
      try {
        vary.push_back(parse_vary(entries[k], "\"" + entries[k] + "\""));
      } catch (const InputError& e) {
        r.fail(at, e.what());
      }
    }
    try {
      cartesian_product(vary);
    } catch (const InputError& e) {
      r.fail("ensemble.vary", e.what());
    }
  }

  if (auto* procs = R["processes"].as_table())
    for (auto&& [k, node] : *procs) {
      ProcessConfig cfg;
      for (auto&& [pk, pv] : *node.as_table()) cfg[std::string(pk.str())] = param_of(pv);
      sc.processes[std::string(k.str())] = cfg;
    }
  return out;
}

LoadedScenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  toml::table input = read_toml_file(path);
  for (const std::string& o : overrides) apply_override(input, o);
  return resolve_scenario(input, path);
}

std::string to_toml_text(const toml::table& t) {
  std::ostringstream s;
  s << toml::toml_formatter{t};
  return s.str();
}

std::string to_json_text(const toml::table& t) {
  std::ostringstream s;
  s << toml::json_formatter{t};
  return s.str();
}

}  // namespace sempp::io
