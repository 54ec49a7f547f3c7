#pragma once
// Scenario files (TOML). Reading checks every key against the schema (sim/schema.hpp): syntax
// errors with line and column, unknown keys with the closest valid key, wrong types, values out
// of range, missing required keys; then fills in defaults, converts unit suffixes to SI and
// checks the cross-references (types, walls, dimensions). The result is the resolved scenario,
// both as a TOML tree (written to the run's manifest) and as a Scenario.
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "sempp/sim/scenario.hpp"

namespace sempp::io {

struct LoadedScenario {
  Scenario scenario;
  toml::table resolved;  // every key, defaults included, SI values
};

// Parses TOML text (`name` labels errors: "name:line:col: ...").
toml::table parse_toml(const std::string& text, const std::string& name);
toml::table read_toml_file(const std::string& path);

// Applies one "--set key.path=value" override. Paths into arrays of tables take an index or, for
// tables with a `name` key, the name: stages.load.dt, stages.0.dt.
void apply_override(toml::table& root, const std::string& assignment);

// Validates and resolves a parsed scenario; `name` labels error messages.
LoadedScenario resolve_scenario(const toml::table& input, const std::string& name);

// Reads FILE, applies overrides, resolves.
LoadedScenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

std::string to_toml_text(const toml::table& t);
std::string to_json_text(const toml::table& t);

}  // namespace sempp::io
