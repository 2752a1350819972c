#pragma once
// Errors that reach the user, all demix::Error. InputError means the user asked for something
// invalid: the command line prints its message and exits with code 2 without touching any output.
// FileError is an InputError about one file (it cannot be written, renamed or read): it names the
// path and the operating system's reason. SimulationError is a run that went physically wrong
// (exit code 3).
#include <stdexcept>
#include <string>

namespace demix {

/// Base of every error demix reports to the user.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

class InputError : public Error {
 public:
  explicit InputError(const std::string& what) : Error(what) {}
};

/// A file that cannot be written, published or read; the message names the path and the reason.
class FileError : public InputError {
 public:
  explicit FileError(const std::string& what) : InputError(what) {}
};

/// A run that went physically wrong (NaN, runaway overlap, particle lost).
class SimulationError : public Error {
 public:
  explicit SimulationError(const std::string& what) : Error(what) {}
};

}  // namespace demix
