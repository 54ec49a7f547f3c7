#include "sempp/sim/schema.hpp"

#include <algorithm>
#include <sstream>

#include "sempp/core/error.hpp"

namespace sempp {

const KeySpec* Schema::key(const std::string& pattern) const {
  for (const KeySpec& k : keys)
    if (k.path == pattern) return &k;
  return nullptr;
}

const TableSpec* Schema::table(const std::string& pattern) const {
  for (const TableSpec& t : tables)
    if (t.path == pattern) return &t;
  return nullptr;
}

std::vector<std::string> Schema::children(const std::string& pattern) const {
  std::vector<std::string> out;
  const std::string prefix = pattern.empty() ? "" : pattern + ".";
  auto add = [&](const std::string& path) {
    if (path.rfind(prefix, 0) != 0) return;
    std::string rest = path.substr(prefix.size());
    rest = rest.substr(0, rest.find('.'));
    if (rest.size() > 2 && rest.compare(rest.size() - 2, 2, "[]") == 0) rest.resize(rest.size() - 2);
    if (!rest.empty() && rest != "*" && std::find(out.begin(), out.end(), rest) == out.end()) out.push_back(rest);
  };
  for (const KeySpec& k : keys) add(k.path);
  for (const TableSpec& t : tables) add(t.path);
  return out;
}

std::string describe_kind(ValueKind kind) {
  switch (kind) {
    case ValueKind::Boolean: return "boolean";
    case ValueKind::Integer: return "integer";
    case ValueKind::Number: return "number";
    case ValueKind::String: return "string";
    case ValueKind::Numbers: return "array of numbers";
    case ValueKind::Strings: return "array of strings";
  }
  return "value";
}

std::string describe_range(const KeySpec& k) {
  if (!k.choices.empty()) {
    std::string s = "one of ";
    for (std::size_t i = 0; i < k.choices.size(); ++i) s += (i ? ", " : "") + k.choices[i];
    return s;
  }
  const bool has_min = k.min > -std::numeric_limits<double>::infinity();
  const bool has_max = k.max < std::numeric_limits<double>::infinity();
  if (has_min && has_max)
    return std::string("in ") + (k.min_exclusive ? "(" : "[") + format_double(k.min) + ", " + format_double(k.max) +
           (k.max_exclusive ? ")" : "]");
  if (has_min) return (k.min_exclusive ? "> " : ">= ") + format_double(k.min);
  if (has_max) return (k.max_exclusive ? "< " : "<= ") + format_double(k.max);
  return "";
}

std::string describe_value(const ParamValue& v) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_double(d); }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
    std::string operator()(const std::vector<double>& a) const {
      std::string s = "[";
      for (std::size_t i = 0; i < a.size(); ++i) s += (i ? ", " : "") + format_double(a[i]);
      return s + "]";
    }
    std::string operator()(const std::vector<std::string>& a) const {
      std::string s = "[";
      for (std::size_t i = 0; i < a.size(); ++i) s += (i ? ", \"" : "\"") + a[i] + "\"";
      return s + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

std::string closest_name(const std::string& name, const std::vector<std::string>& candidates) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  };
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, name.size() / 2) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = distance(name, c);
    if (d < best_d) best = c, best_d = d;
  }
  return best;
}

std::string Schema::markdown() const {
  std::ostringstream md;
  for (const TableSpec& t : tables) {
    std::string shown = "[" + t.path + "]", prefix = t.path + ".";
    if (t.kind == TableSpec::Kind::Array) shown = "[[" + t.path + "]]", prefix = t.path + "[].";
    if (t.kind == TableSpec::Kind::Named) shown = "[" + t.path + ".NAME]", prefix = t.path + ".*.";
    md << "### `" << shown << "`\n\n" << t.doc << "\n\n";
    std::ostringstream rows;
    for (const KeySpec& k : keys) {
      if (k.path.rfind(prefix, 0) != 0 || k.path.find('.', prefix.size()) != std::string::npos) continue;
      rows << "| `" << k.path.substr(prefix.size()) << "` | " << describe_kind(k.kind) << " | " << k.unit << " | "
           << (k.default_value ? describe_value(*k.default_value) : (k.required ? "required" : "—")) << " | "
           << describe_range(k) << " | " << k.doc << " |\n";
    }
    if (!rows.str().empty())
      md << "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n" << rows.str() << "\n";
  }
  return md.str();
}

}  // namespace sempp
