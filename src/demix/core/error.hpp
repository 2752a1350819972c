#pragma once
// Errors that reach the user. InputError means the user asked for something invalid: the
// command line prints its message and exits with code 2 without touching any output.
#include <stdexcept>
#include <string>

namespace demix {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// A run that went physically wrong (NaN, runaway overlap, particle lost).
class SimulationError : public std::runtime_error {
 public:
  explicit SimulationError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace demix
