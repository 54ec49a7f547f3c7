#pragma once
// `sempp ensemble`, its pure parts: parameter variations (the Cartesian product of "--vary
// KEY.PATH=V1,V2,..." lists), their directory names, the [ensemble] table of a scenario file, and
// the summary of replicas (mean and sample standard deviation of observables.csv, row by row).
// The spawning of the runs lives in apps/commands_ensemble.cpp.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace sempp::io {

// One varied key: each value is given to a run as --set KEY=VALUE.
struct Vary {
  std::string key;
  std::vector<std::string> values;
  std::string origin;  // the entry as the user wrote it, for errors: `--vary a.b=1,2`
};

// Parses "KEY.PATH=V1,V2,..."; commas inside [...] or quotes do not split (array values).
// `origin` names the entry in errors. Throws InputError.
Vary parse_vary(const std::string& spec, const std::string& origin);

// One point of the product: (key, value) for every varied key, and its directory name.
struct Variation {
  std::vector<std::pair<std::string, std::string>> values;
  std::string name;
  std::vector<std::string> overrides() const;  // "KEY=VALUE" for --set
};

// Every combination, the first list varying slowest; one variation named "base" when nothing
// varies. Throws InputError when a key is varied twice or two variations get the same name.
std::vector<Variation> cartesian_product(const std::vector<Vary>& vary);

// Directory name: per key its last path component (the full path where two keys share it), '=',
// the value; joined by '_'; characters unsafe in file names replaced. "base" when empty.
std::string variation_name(const std::vector<std::pair<std::string, std::string>>& values);

// What to run: the [ensemble] table of the resolved scenario, replaced by the command line where
// given (a non-empty `cli_vary` replaces the file's whole list).
struct EnsembleSpec {
  int replicas = 1;
  std::vector<Vary> vary;
};
EnsembleSpec ensemble_spec(const toml::table& resolved, std::optional<int> cli_replicas,
                           const std::vector<std::string>& cli_vary);

// Checks every varied key and value as `sempp run FILE --set ...` would read them, one value at a
// time (errors name the entry), then every variation as its run would start (initial state built,
// Simulation::check_start: the stability bound of dt among others). Throws InputError.
void validate_variations(const std::string& file, const std::vector<std::string>& overrides,
                         const std::vector<Vary>& vary, const std::vector<Variation>& variations);

// Throws InputError when a --set override sets a varied key (which value would the runs get?).
void reject_set_conflicts(const std::vector<std::string>& overrides, const std::vector<Vary>& vary);

// A table of numbers with a header line (observables.csv).
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};
Table parse_table(const std::string& text, const std::string& name);  // throws RuntimeError

// Mean and sample standard deviation (n - 1; 0 for one replica) of every column but `time`, row
// by row, over the replicas of one variation.
struct ReplicaStats {
  std::size_t replicas = 0;
  std::vector<std::string> columns;  // without time
  std::vector<double> times;
  std::vector<std::vector<double>> mean, sd;  // [row][column]
};
// `names` label the replicas in errors: replicas must share columns, row counts and times.
ReplicaStats replica_stats(const std::vector<Table>& replicas, const std::vector<std::string>& names);

// summary.csv: one column per varied key, replicas, time, then X_mean, X_sd for the union of the
// columns (first seen first); empty cells where a variation lacks a column.
std::string summary_csv(const std::vector<std::string>& varied_keys,
                        const std::vector<std::pair<const Variation*, ReplicaStats>>& groups);

}  // namespace sempp::io
