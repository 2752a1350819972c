# The `demix` Python package: the extension module demix._core (pybind11) over the same
# libraries as the command, and the pure-Python part python/demix, both put together in
# ${PROJECT_BINARY_DIR}/python/demix so that PYTHONPATH=build/python imports it (docs/python.md).
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation of the module (the libraries it links are not LTO objects, and
# its LTO link runs serially over every object of the engine, slow on two cores).
pybind11_add_module(demix_python MODULE NO_EXTRAS
  src/module.cpp
  src/convert.cpp
  src/run_bindings.cpp
  src/simulation_bindings.cpp
  src/command_bindings.cpp
)
target_link_libraries(demix_python PRIVATE demix_cli)
set(DEMIX_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/demix)
set_target_properties(demix_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${DEMIX_PYTHON_DIR})

# The pure-Python files, copied beside the extension at every build.
file(GLOB DEMIX_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/demix/*.py)
foreach(src ${DEMIX_PYTHON_SOURCES})
  get_filename_component(name ${src} NAME)
  list(APPEND DEMIX_PYTHON_COPIES ${DEMIX_PYTHON_DIR}/${name})
  add_custom_command(OUTPUT ${DEMIX_PYTHON_DIR}/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src}
                     ${DEMIX_PYTHON_DIR}/${name} DEPENDS ${src})
endforeach()
add_custom_target(demix_python_sources ALL DEPENDS ${DEMIX_PYTHON_COPIES})
add_dependencies(demix_python demix_python_sources)
