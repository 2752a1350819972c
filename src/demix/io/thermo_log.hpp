#pragma once
// thermo.csv of a run: rows are collected in memory and the whole file is rewritten under a
// temporary name and renamed into place at each publication, so that thermo.csv is never a
// half-written file, even when the run is killed. A restarted run keeps the rows up to its
// checkpoint and writes the later ones again.
#include <cstdint>
#include <string>

namespace demix {

class ThermoLog {
 public:
  /// A new log with the given header line (without newline); publishes the header.
  ThermoLog(std::string path, const std::string& header);
  /// Continues the published log at `path`, keeping its header and its first `rows` rows.
  /// Throws InputError if the file is missing, has another header or fewer rows.
  static ThermoLog resume(std::string path, const std::string& header, std::int64_t rows);

  void add(const std::string& row);  ///< one row, without newline
  void publish() const;
  std::int64_t rows() const { return rows_; }

 private:
  ThermoLog() = default;
  std::string path_, text_;
  std::int64_t rows_ = 0;
};

}  // namespace demix
