#pragma once
// The scenario schema as data: every key with its kind, unit, default, range and meaning. One
// schema serves the file reader (validation, defaults, error messages), `sempp check` and the
// generated reference in docs/scenarios.md.
//
// Paths: "system.seed"; "*" stands for a name chosen by the user ("cell_types.*.radius"), "[]"
// for the entries of an array of tables ("stages[].dt").
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace sempp {

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>, std::vector<std::string>>;

enum class ValueKind { Boolean, Integer, Number, String, Numbers, Strings };

struct KeySpec {
  std::string path;
  ValueKind kind = ValueKind::Number;
  std::string unit;  // SI unit of the value after unit conversion, or a reference unit like "r_eq"
  std::optional<ParamValue> default_value;  // absent: required when `required`, else optional
  bool required = false;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false, max_exclusive = false;
  std::vector<std::string> choices;  // allowed strings (String, Strings)
  std::string doc;
};

inline KeySpec key_spec(std::string path, ValueKind kind, std::string unit, std::string doc) {
  KeySpec k;
  k.path = std::move(path);
  k.kind = kind;
  k.unit = std::move(unit);
  k.doc = std::move(doc);
  return k;
}

struct TableSpec {
  enum class Kind { Fixed, Named, Array } kind = TableSpec::Kind::Fixed;
  std::string path;
  std::string doc;
};

struct Schema {
  std::vector<TableSpec> tables;
  std::vector<KeySpec> keys;

  const KeySpec* key(const std::string& pattern) const;
  const TableSpec* table(const std::string& pattern) const;
  // Names that may follow `pattern` + "." (keys and sub-tables), for suggestions.
  std::vector<std::string> children(const std::string& pattern) const;

  // Markdown reference of every table and key.
  std::string markdown() const;
};

// "in (0, 1]", ">= 1", "one of a, b", "" when unrestricted.
std::string describe_range(const KeySpec& k);
std::string describe_value(const ParamValue& v);
std::string describe_kind(ValueKind kind);

// The valid name closest to `name` (edit distance), or "" when none is close.
std::string closest_name(const std::string& name, const std::vector<std::string>& candidates);

// The schema of scenario files, processes' tables included.
const Schema& scenario_schema();

}  // namespace sempp
