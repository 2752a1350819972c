#pragma once
// Small CSV/text writers for the derived results (clusters, segregation index, shear band,
// kinetic theory): named columns, numbers with 10 significant digits, `nan` where undefined,
// written under a temporary name and renamed into place.
#include <string>
#include <vector>

#include "demix/core/atomic_file.hpp"

namespace demix::analysis {

/// A table of named numeric columns, one row per entry of `rows`.
struct NumericTable {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
};

/// CSV text of the table (header line, then rows; NaN as `nan`, ±inf as `inf`/`-inf`).
std::string table_csv_text(const NumericTable& t);

/// demix::write_file_atomically (core/atomic_file.hpp), under the name the `analyze` commands use.
inline void write_text_atomically(const std::string& path, const std::string& text) {
  demix::write_file_atomically(path, text);
}

}  // namespace demix::analysis
