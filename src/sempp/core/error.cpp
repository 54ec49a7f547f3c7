#include "sempp/core/error.hpp"

#include <charconv>

namespace sempp {

std::string format_double(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void require(bool ok, const std::string& name, const std::string& range, double value) {
  if (!ok) throw InputError(name + " must be " + range + " (got " + format_double(value) + ")");
}

}  // namespace sempp
