#pragma once
// Error types. InputError: the user's input is invalid (one line: what, where, what is allowed).
// RuntimeError: a run cannot continue (non-finite position, unwritable output, ...).
// GuardError: a numerical guard stopped the run (non-finite position, too large a step); the
// state it stopped in is worth a final frame.
#include <stdexcept>
#include <string>

namespace sempp {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RuntimeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct GuardError : RuntimeError {
  using RuntimeError::RuntimeError;
};

// Throws InputError "NAME must be RANGE (got VALUE)" unless ok.
void require(bool ok, const std::string& name, const std::string& range, double value);

std::string format_double(double v);  // shortest representation that round-trips

}  // namespace sempp
