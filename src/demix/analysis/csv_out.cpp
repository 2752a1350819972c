#include "demix/analysis/csv_out.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "demix/core/error.hpp"

namespace demix::analysis {

std::string table_csv_text(const NumericTable& t) {
  std::string s;
  for (std::size_t c = 0; c < t.head.size(); ++c) {
    if (c) s += ',';
    s += t.head[c];
  }
  s += '\n';
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) s += ',';
      if (std::isnan(row[c])) {
        s += "nan";
      } else if (std::isinf(row[c])) {
        s += row[c] > 0 ? "inf" : "-inf";
      } else {
        s += fmt::format("{:.10g}", row[c]);
      }
    }
    s += '\n';
  }
  return s;
}

}  // namespace demix::analysis
