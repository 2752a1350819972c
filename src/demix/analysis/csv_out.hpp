#pragma once
// The CSV module of demix (core/csv.hpp) and the atomic write (core/atomic_file.hpp) under the
// names the `analyze` subcommands (apps/demix/cmd_analyze_derived.cpp) use; new code includes
// those headers.
#include <string>

#include "demix/core/atomic_file.hpp"
#include "demix/core/csv.hpp"

namespace demix::analysis {

using demix::NumericTable;
using demix::table_csv_text;

/// demix::write_file_atomically (core/atomic_file.hpp).
inline void write_text_atomically(const std::string& path, const std::string& text) {
  demix::write_file_atomically(path, text);
}

}  // namespace demix::analysis
