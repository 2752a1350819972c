// demix._core: the C++ library of demix for Python (pybind11). The package python/demix wraps it
// (docs/python.md). Errors of the library become Python exceptions with the command line's
// message: InputError (bad input; a ValueError) and SimulationError (a run gone physically wrong).
#include "bindings.hpp"
#include "demix/core/build_info.hpp"
#include "demix/core/error.hpp"

PYBIND11_MODULE(_core, m) {
  using namespace demix::python;
  m.doc() = "demix: soft-sphere DEM and analysis of shear-induced segregation (C++ core)";
  static py::exception<demix::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<demix::SimulationError> simulation_error(m, "SimulationError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const demix::InputError& e) {
      input_error(e.what());
    } catch (const demix::SimulationError& e) {
      simulation_error(e.what());
    }
  });
  m.attr("__version__") = demix::build_info().version;
  m.def(
      "build_info", [] { return demix::build_info_text(); },
      "What this build is: version, commit, compiler, options (as `demix --version` prints)");
  bind_runs(m);
  bind_simulation(m);
  bind_commands(m);
}
