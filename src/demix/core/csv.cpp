#include "demix/core/csv.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "demix/core/error.hpp"

namespace demix {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot open CSV file '{}'", path));
  CsvTable t;
  t.path_ = path;
  std::string line;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    std::vector<std::string> fields = split(s);
    if (!have_header) {
      for (const std::string& name : fields) {
        if (name.empty()) throw InputError(fmt::format("{}:{}: empty column name in header", path, line_no));
        if (t.columns_.count(name) != 0)
          throw InputError(fmt::format("{}:{}: column '{}' appears twice in header", path, line_no, name));
        t.names_.push_back(name);
        t.columns_[name] = {};
      }
      have_header = true;
      continue;
    }
    if (fields.size() != t.names_.size())
      throw InputError(fmt::format("{}:{}: {} fields, but the header has {} columns", path, line_no, fields.size(),
                                   t.names_.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string& f = fields[c];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size() || errno == ERANGE)
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", path, line_no, t.names_[c], f));
      t.columns_[t.names_[c]].push_back(v);
    }
    t.lines_.push_back(line_no);
    ++t.rows_;
  }
  if (!have_header) throw InputError(fmt::format("CSV file '{}' has no header row", path));
  return t;
}

bool CsvTable::has(const std::string& column) const { return columns_.count(column) != 0; }

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const auto it = columns_.find(name);
  if (it == columns_.end()) {
    std::string present;
    for (const std::string& n : names_) present += (present.empty() ? "" : ", ") + n;
    throw InputError(fmt::format("CSV file '{}' has no column '{}' (columns: {})", path_, name, present));
  }
  return it->second;
}

std::string format17(double value) { return fmt::format("{:.17g}", value); }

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

}  // namespace demix
