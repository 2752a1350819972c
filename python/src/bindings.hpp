#pragma once
// The parts of the demix._core extension module (python/src/module.cpp puts them together).
#include <pybind11/pybind11.h>

#include "demix/analysis/dataset.hpp"

namespace demix::python {

namespace py = pybind11;

/// One frame's particles as arrays: id, species, motion (−1 free), radius, pos/vel/omega (N × 3).
py::dict frame_dict(const analysis::Frame& f);

void bind_runs(py::module_& m);
void bind_simulation(py::module_& m);
void bind_commands(py::module_& m);

}  // namespace demix::python
