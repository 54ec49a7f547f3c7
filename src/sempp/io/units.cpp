#include "sempp/io/units.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <vector>

#include "sempp/core/error.hpp"

namespace sempp::units {

namespace {

// (suffix, factor to SI); factors below 1 are applied as a division by their (exact) inverse, so
// "10 um" reads as exactly 1e-05, the double nearest to 10 um.
using Table = std::vector<std::pair<std::string, double>>;

const std::map<std::string, Table>& tables() {
  static const std::map<std::string, Table> t = {
      {"m", {{"m", 1.0}, {"mm", 1e-3}, {"um", 1e-6}, {"µm", 1e-6}, {"nm", 1e-9}}},
      {"s", {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"min", 60.0}, {"h", 3600.0}}},
      {"K", {{"K", 1.0}}},
      {"N/m", {{"N/m", 1.0}, {"mN/m", 1e-3}, {"uN/m", 1e-6}, {"pN/um", 1e-6}, {"nN/um", 1e-3}}},
      {"N s/m", {{"N s/m", 1.0}, {"Pa s m", 1.0}, {"mN s/m", 1e-3}}},
      {"m^2/s", {{"m^2/s", 1.0}, {"um^2/s", 1e-12}, {"um^2/min", 1e-12 / 60.0}}},
      {"J", {{"J", 1.0}, {"fJ", 1e-15}, {"aJ", 1e-18}}},
  };
  return t;
}

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

}  // namespace

std::string accepted(const std::string& si_unit) {
  const auto it = tables().find(si_unit);
  if (it == tables().end()) return si_unit;
  std::string out;
  for (const auto& [name, f] : it->second) out += (out.empty() ? "" : ", ") + name;
  return out;
}

double parse(const std::string& text, const std::string& si_unit) {
  const std::string s = trim(text);
  double value = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), value);
  if (res.ec != std::errc())
    throw InputError("expected a number with an optional unit (" + accepted(si_unit) + "), got \"" + text + "\"");
  const std::string unit = trim(std::string(res.ptr, s.data() + s.size()));
  if (unit.empty() || unit == si_unit) return value;
  const auto it = tables().find(si_unit);
  if (it != tables().end())
    for (const auto& [name, factor] : it->second)
      if (name == unit) return factor < 1.0 ? value / std::round(1.0 / factor) : value * factor;
  if (si_unit.empty()) throw InputError("a plain number is expected, without unit (got \"" + text + "\")");
  throw InputError("unit \"" + unit + "\" does not fit this key; use " + accepted(si_unit));
}

}  // namespace sempp::units
