#pragma once
// CSV tables, as every command of demix reads and writes them: a header row of column names,
// comma-separated numbers, '#' comment lines and blank lines ignored on reading. Numbers are
// written either with 17 significant digits (format17: round-trips a double exactly; the
// continuum commands) or with 10 (table_csv_text: the analysis tables), NaN as `nan` and ±inf as
// `inf`/`-inf`. Files are written with write_file_atomically (core/atomic_file.hpp). Reading
// errors name the file, the line and the column.
#include <map>
#include <string>
#include <vector>

namespace demix {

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

/// A table of named numeric columns, one row per entry of `rows`.
struct NumericTable {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
};

/// CSV text of the table: the header line, then the rows with 10 significant digits (NaN as
/// `nan`, ±inf as `inf`/`-inf`).
std::string table_csv_text(const NumericTable& t);

}  // namespace demix
