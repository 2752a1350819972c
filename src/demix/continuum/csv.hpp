#pragma once
// Small CSV reader/writer for the continuum module: header row of column names, comma-separated
// numbers, '#' comment lines and blank lines ignored. Errors name the file, the line and the
// column.
#include <map>
#include <string>
#include <vector>

#include "demix/core/atomic_file.hpp"

namespace demix::continuum {

/// A numeric table read from CSV: columns by name, all of equal length.
class CsvTable {
 public:
  /// Reads `path`; throws InputError naming the file and line on any malformed row.
  static CsvTable read(const std::string& path);

  [[nodiscard]] bool has(const std::string& column) const;
  /// The column `name`; throws InputError (naming the file and the columns present) if absent.
  [[nodiscard]] const std::vector<double>& column(const std::string& name) const;
  [[nodiscard]] std::size_t rows() const { return rows_; }
  /// Column names in header order.
  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// 1-based line number in the file of data row `row` (for error messages).
  [[nodiscard]] int line_of(std::size_t row) const { return lines_.at(row); }

 private:
  std::string path_;
  std::vector<std::string> names_;
  std::map<std::string, std::vector<double>> columns_;
  std::vector<int> lines_;
  std::size_t rows_ = 0;
};

/// Formats a number with 17 significant digits (round-trips a double exactly).
std::string format17(double value);

/// demix::write_file_atomically (core/atomic_file.hpp), under the name its callers in the
/// continuum commands use.
inline void write_file_atomically(const std::string& path, const std::string& contents) {
  demix::write_file_atomically(path, contents);
}

}  // namespace demix::continuum
