#pragma once
// Values with a unit suffix in scenario files: "10 um", "200 s", "5 mN/m". A key's unit (from the
// schema) decides which suffixes it accepts; the value is converted to that SI unit. Keys in
// reference units (r_eq, u0_intra) and dimensionless keys accept only a plain number (or their
// own unit name, factor 1).
#include <optional>
#include <string>

namespace sempp::units {

// Parses "NUMBER [UNIT]" for a key whose SI unit is `si_unit`. Throws InputError with a message
// listing the accepted suffixes.
double parse(const std::string& text, const std::string& si_unit);

// The accepted suffixes for an SI unit, e.g. "m, mm, um, nm" (empty: none besides the unit).
std::string accepted(const std::string& si_unit);

}  // namespace sempp::units
