cmake_minimum_required(VERSION 3.25)
project(demix VERSION 0.1.0 LANGUAGES C CXX)

# demix: soft-sphere DEM and analysis of shear-induced segregation in dense granular mixtures.
# Layout: src/demix/<module> are libraries, apps/demix the `demix` command, tests/ the ctest suite.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DEMIX_WERROR "Treat compiler warnings as errors" OFF)
option(DEMIX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DEMIX_NATIVE "Tune for the build machine (-march=native)" ON)
option(DEMIX_BUILD_TESTS "Build the test suite" ON)
# The Python module links the static libraries into a shared object: they are compiled as
# position-independent code, without semantic interposition so that calls inside the libraries
# inline and bind locally as in the executable. Not with the sanitizers (an instrumented module
# cannot be loaded into an uninstrumented Python).
option(DEMIX_PYTHON "Build the demix Python module (pybind11)" ON)
if(DEMIX_SANITIZE)
  set(DEMIX_PYTHON OFF)
endif()
if(DEMIX_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

include(cmake/warnings.cmake)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Eigen3 REQUIRED NO_MODULE)
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian's Python, which has numpy/h5py/matplotlib")

add_subdirectory(src/demix)
add_subdirectory(apps/demix)
if(DEMIX_PYTHON)
  add_subdirectory(python)
endif()

if(DEMIX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
