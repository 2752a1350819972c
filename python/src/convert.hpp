#pragma once
// Conversions between the library's values and Python's: tables as dicts of numpy arrays keyed
// by the CSV column names, and keyword options checked like the command line's options.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <set>
#include <string>
#include <vector>

#include "demix/core/csv.hpp"

namespace demix::python {

namespace py = pybind11;

/// {column name: float64 array}, in the table's column order.
py::dict table_dict(const NumericTable& t);
/// The same for a CSV file that a command wrote (the CSV's own numbers, as the command wrote them).
py::dict csv_dict(const std::string& path);

/// Keyword options of one call, taken one by one into the request's fields; what is left at the
/// end is an unknown option (TypeError naming it and the allowed ones), as the command line
/// refuses an unknown flag. Keys are the command line's option names with '-' → '_'.
class Options {
 public:
  Options(py::kwargs kw, std::string call) : kw_(std::move(kw)), call_(std::move(call)) {}

  /// Sets `into` from the keyword `key` when given and not None.
  template <class T>
  void take(const char* key, T& into) {
    allowed_.insert(key);
    if (!kw_.contains(key)) return;
    const py::object v = kw_[key];
    if (v.is_none()) return;
    try {
      into = v.cast<T>();
    } catch (const py::cast_error&) {
      throw py::type_error(call_ + ": " + key + "=" + std::string(py::str(v)) + " has the wrong type");
    }
  }
  /// Throws TypeError for a keyword no take() asked for.
  void finish() const;

 private:
  py::kwargs kw_;
  std::string call_;
  std::set<std::string> allowed_;
};

}  // namespace demix::python
