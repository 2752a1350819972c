#include "convert.hpp"

namespace demix::python {

py::dict table_dict(const NumericTable& t) {
  py::dict out;
  const std::size_t n = t.rows.size();
  for (std::size_t c = 0; c < t.head.size(); ++c) {
    py::array_t<double> col(static_cast<py::ssize_t>(n));
    auto v = col.mutable_unchecked<1>();
    for (std::size_t r = 0; r < n; ++r) v(static_cast<py::ssize_t>(r)) = t.rows[r][c];
    out[py::str(t.head[c])] = col;
  }
  return out;
}

py::dict csv_dict(const std::string& path) {
  const CsvTable t = CsvTable::read(path);
  py::dict out;
  for (const std::string& name : t.names()) {
    const std::vector<double>& c = t.column(name);
    py::array_t<double> col(static_cast<py::ssize_t>(c.size()));
    std::copy(c.begin(), c.end(), col.mutable_data());
    out[py::str(name)] = col;
  }
  return out;
}

void Options::finish() const {
  for (const auto& item : kw_) {
    const std::string key = py::str(item.first);
    if (allowed_.count(key)) continue;
    std::string list;
    for (const std::string& a : allowed_) list += (list.empty() ? "" : ", ") + a;
    throw py::type_error(call_ + ": unknown option '" + key + "'; allowed: " + list);
  }
}

}  // namespace demix::python
