#include "sempp/io/ensemble.hpp"

#include "sempp/io/run.hpp"
#include "sempp/sim/simulation.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "sempp/core/error.hpp"
#include "sempp/io/run.hpp"
#include "sempp/io/scenario_file.hpp"
#include "sempp/sim/simulation.hpp"

namespace sempp::io {

namespace {

constexpr std::size_t kMaxVariations = 100000;

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// Splits at commas outside brackets and quotes.
std::vector<std::string> split_values(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[') {
      ++depth;
    } else if (c == ']') {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.push_back(trim(cur));
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(trim(cur));
  return out;
}

// A file-name-safe form: letters, digits and . _ + - kept, quotes and brackets dropped, the rest '-'.
std::string safe_name(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '.' || c == '_' || c == '+' || c == '-') out += static_cast<char>(c);
    else if (c != '"' && c != '\'' && c != '[' && c != ']') out += '-';
  }
  return out.empty() ? "none" : out;
}

std::string last_component(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> out;
  for (std::size_t at = 0;;) {
    const std::size_t comma = line.find(',', at);
    out.push_back(line.substr(at, comma - at));
    if (comma == std::string::npos) return out;
    at = comma + 1;
  }
}

}  // namespace

Vary parse_vary(const std::string& spec, const std::string& origin) {
  auto fail = [&](const std::string& message) { throw InputError(origin + ": " + message); };
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos) fail("expected KEY.PATH=V1,V2,...");
  Vary v{trim(spec.substr(0, eq)), split_values(spec.substr(eq + 1)), origin};
  if (v.key.empty()) fail("the key is missing (expected KEY.PATH=V1,V2,...)");
  if (v.key == "system.seed") fail("each replica has its own seed (base + replica index): set the base with --seed");
  if (v.key == "ensemble" || v.key.rfind("ensemble.", 0) == 0) fail("the [ensemble] table cannot be varied");
  std::map<std::string, std::string> names;
  for (const std::string& value : v.values) {
    if (value.empty()) fail("empty value (expected KEY.PATH=V1,V2,...)");
    const auto [it, fresh] = names.emplace(safe_name(value), value);
    if (!fresh)
      fail(it->second == value ? "value " + value + " is given twice"
                               : "values " + it->second + " and " + value + " give the same directory name");
  }
  return v;
}

std::vector<std::string> Variation::overrides() const {
  std::vector<std::string> out;
  for (const auto& [key, value] : values) out.push_back(key + "=" + value);
  return out;
}

std::string variation_name(const std::vector<std::pair<std::string, std::string>>& values) {
  if (values.empty()) return "base";
  std::map<std::string, int> uses;
  for (const auto& kv : values) ++uses[last_component(kv.first)];
  std::string name;
  for (const auto& [key, value] : values) {
    const std::string shown = uses[last_component(key)] > 1 ? key : last_component(key);
    if (!name.empty()) name += '_';
    name += safe_name(shown) + "=" + safe_name(value);
  }
  return name;
}

std::vector<Variation> cartesian_product(const std::vector<Vary>& vary) {
  std::size_t total = 1;
  for (std::size_t a = 0; a < vary.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b)
      if (vary[a].key == vary[b].key) throw InputError(vary[a].origin + ": " + vary[a].key + " is varied twice");
    total *= vary[a].values.size();
    if (total > kMaxVariations)
      throw InputError(vary[a].origin + ": more than " + std::to_string(kMaxVariations) + " variations");
  }
  std::vector<Variation> out;
  std::vector<std::size_t> pick(vary.size(), 0);  // an odometer, the last list turning fastest
  std::set<std::string> names;
  for (std::size_t n = 0; n < total; ++n) {
    Variation v;
    for (std::size_t a = 0; a < vary.size(); ++a) v.values.emplace_back(vary[a].key, vary[a].values[pick[a]]);
    v.name = variation_name(v.values);
    if (!names.insert(v.name).second) throw InputError("two variations share the directory name " + v.name);
    out.push_back(std::move(v));
    for (std::size_t a = vary.size(); a-- > 0;) {
      if (++pick[a] < vary[a].values.size()) break;
      pick[a] = 0;
    }
  }
  return out;
}

EnsembleSpec ensemble_spec(const toml::table& resolved, std::optional<int> cli_replicas,
                           const std::vector<std::string>& cli_vary) {
  EnsembleSpec spec;
  const toml::table* file = resolved["ensemble"].as_table();
  if (file) spec.replicas = static_cast<int>((*file)["replicas"].value<std::int64_t>().value_or(1));
  if (cli_replicas) {
    if (*cli_replicas < 1) throw InputError("--replicas must be >= 1 (got " + std::to_string(*cli_replicas) + ")");
    spec.replicas = *cli_replicas;
  }
  if (!cli_vary.empty()) {
    for (const std::string& s : cli_vary) spec.vary.push_back(parse_vary(s, "--vary " + s));
  } else if (const toml::array* list = file ? (*file)["vary"].as_array() : nullptr) {
    std::size_t i = 0;
    for (auto&& node : *list) {
      const std::string s = node.value<std::string>().value_or("");
      spec.vary.push_back(parse_vary(s, "ensemble.vary[" + std::to_string(i++) + "] = \"" + s + "\""));
    }
  }
  return spec;
}

void validate_variations(const std::string& file, const std::vector<std::string>& overrides,
                         const std::vector<Vary>& vary, const std::vector<Variation>& variations) {
  for (const Vary& v : vary) {
    for (const std::string& value : v.values) {
      std::vector<std::string> with = overrides;
      with.push_back(v.key + "=" + value);
      try {
        load_scenario(file, with);
      } catch (const InputError& e) {
        throw InputError(v.origin + ": value " + value + ": " + e.what());
      }
    }
  }
  // Every combination, as its run would start: the initial state built and checked (a dt above
  // the stability bound of the initial state, walls, the box), not only the file's keys.
  for (const Variation& var : variations) {
    std::vector<std::string> with = overrides;
    for (const std::string& o : var.overrides()) with.push_back(o);
    try {
      make_simulation(load_scenario(file, with), file)->check_start();
    } catch (const InputError& e) {
      throw InputError("variation " + var.name + ": " + e.what());
    }
  }
}

void reject_set_conflicts(const std::vector<std::string>& overrides, const std::vector<Vary>& vary) {
  for (const Vary& v : vary)
    for (const std::string& o : overrides)
      if (o.substr(0, o.find('=')) == v.key) throw InputError(v.origin + ": " + v.key + " is also given by --set " + o);
}

Table parse_table(const std::string& text, const std::string& name) {
  Table t;
  std::size_t line_no = 0;
  for (std::size_t at = 0; at < text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string> fields = split_line(line);
    if (t.header.empty()) {
      t.header = std::move(fields);
      continue;
    }
    const std::string where = name + ":" + std::to_string(line_no);
    if (fields.size() != t.header.size())
      throw RuntimeError(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                         std::to_string(t.header.size()));
    std::vector<double> row;
    for (std::size_t c = 0; c < fields.size(); ++c) {
      char* stop = nullptr;
      row.push_back(std::strtod(fields[c].c_str(), &stop));
      if (fields[c].empty() || *stop != '\0')
        throw RuntimeError(where + ": column " + t.header[c] + ": \"" + fields[c] + "\" is not a number");
    }
    t.rows.push_back(std::move(row));
  }
  if (t.header.empty()) throw RuntimeError(name + ": empty table");
  return t;
}

ReplicaStats replica_stats(const std::vector<Table>& replicas, const std::vector<std::string>& names) {
  ReplicaStats s;
  s.replicas = replicas.size();
  if (replicas.empty()) return s;
  const Table& first = replicas.front();
  std::size_t time_col = first.header.size();
  for (std::size_t c = 0; c < first.header.size(); ++c) {
    if (first.header[c] == "time") time_col = c;
    else s.columns.push_back(first.header[c]);
  }
  if (time_col == first.header.size()) throw RuntimeError(names.front() + ": observables.csv has no time column");
  for (std::size_t r = 1; r < replicas.size(); ++r) {
    const Table& t = replicas[r];
    const std::string pair = names.front() + " and " + names[r];
    if (t.header != first.header) throw RuntimeError("runs " + pair + " differ in the columns of observables.csv");
    if (t.rows.size() != first.rows.size())
      throw RuntimeError("runs " + pair + " differ in the rows of observables.csv (" + std::to_string(first.rows.size()) +
                         " and " + std::to_string(t.rows.size()) + ")");
    for (std::size_t i = 0; i < t.rows.size(); ++i)
      if (t.rows[i][time_col] != first.rows[i][time_col])
        throw RuntimeError("runs " + pair + " differ in the time of row " + std::to_string(i + 1) +
                           " of observables.csv (" + format_double(first.rows[i][time_col]) + " and " +
                           format_double(t.rows[i][time_col]) + ")");
  }
  const double n = static_cast<double>(replicas.size());
  for (std::size_t i = 0; i < first.rows.size(); ++i) {
    s.times.push_back(first.rows[i][time_col]);
    std::vector<double> mean, sd;
    for (std::size_t c = 0; c < first.header.size(); ++c) {
      if (c == time_col) continue;
      double sum = 0;
      for (const Table& t : replicas) sum += t.rows[i][c];
      const double m = sum / n;
      double squares = 0;
      for (const Table& t : replicas) squares += (t.rows[i][c] - m) * (t.rows[i][c] - m);
      mean.push_back(m);
      sd.push_back(replicas.size() > 1 ? std::sqrt(squares / (n - 1)) : 0.0);
    }
    s.mean.push_back(std::move(mean));
    s.sd.push_back(std::move(sd));
  }
  return s;
}

std::string summary_csv(const std::vector<std::string>& varied_keys,
                        const std::vector<std::pair<const Variation*, ReplicaStats>>& groups) {
  std::vector<std::string> columns;
  for (const auto& g : groups)
    for (const std::string& c : g.second.columns)
      if (std::find(columns.begin(), columns.end(), c) == columns.end()) columns.push_back(c);
  std::string out;
  for (const std::string& k : varied_keys) out += csv_field(k) + ",";
  out += "replicas,time";
  for (const std::string& c : columns) {
    out += ',';
    out += csv_field(c + "_mean") + ",";
    out += csv_field(c + "_sd");
  }
  out += "\n";
  for (const auto& [variation, stats] : groups) {
    std::vector<int> where;  // column of the union -> column of this variation, or -1
    for (const std::string& c : columns) {
      const auto it = std::find(stats.columns.begin(), stats.columns.end(), c);
      where.push_back(it == stats.columns.end() ? -1 : static_cast<int>(it - stats.columns.begin()));
    }
    std::string prefix;
    for (const auto& kv : variation->values) prefix += csv_field(kv.second) + ",";
    prefix += std::to_string(stats.replicas) + ",";
    for (std::size_t i = 0; i < stats.times.size(); ++i) {
      out += prefix + format_double(stats.times[i]);
      for (int c : where) {
        if (c < 0) out += ",,";
        else out += ',' + format_double(stats.mean[i][c]) + ',' + format_double(stats.sd[i][c]);
      }
      out += "\n";
    }
  }
  return out;
}

}  // namespace sempp::io
