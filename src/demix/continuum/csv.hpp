#pragma once
// The CSV module of demix (core/csv.hpp) and the atomic write (core/atomic_file.hpp) under the
// names the continuum commands (apps/demix/cmd_continuum.cpp) use; new code includes those headers.
#include <string>

#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"

namespace demix::continuum {

using demix::CsvTable;
using demix::format17;

/// demix::write_file_atomically (core/atomic_file.hpp).
inline void write_file_atomically(const std::string& path, const std::string& contents) {
  demix::write_file_atomically(path, contents);
}

}  // namespace demix::continuum
