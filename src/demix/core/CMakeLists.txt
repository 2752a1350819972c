# demix_core: what every other library shares — particles, materials, vectors, the errors that
# reach the user (error.hpp), atomic file writes (atomic_file.hpp), the JSON number helper
# (json.hpp) and name <-> enum tables (enum_names.hpp).
add_library(demix_core
  particles.cpp
  material.cpp
  atomic_file.cpp
  csv.cpp
)
target_include_directories(demix_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_core PUBLIC demix_options nlohmann_json::nlohmann_json PRIVATE fmt::fmt OpenMP::OpenMP_CXX)

# demix_build_info: what this build is (build_info.hpp): the version, the commit of the source
# tree, the compiler and the options, for `demix --version` and the run logs. The commit is read
# at every build (cmake/git_version.cmake), not at configure time, so that it follows commits and
# edits; the header is rewritten only when it changes, so an unchanged tree rebuilds nothing.
set(DEMIX_GIT_HEADER ${PROJECT_BINARY_DIR}/generated/demix_git_version.hpp)
add_custom_target(demix_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${DEMIX_GIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${DEMIX_GIT_HEADER}
  COMMENT "Reading the git commit of the source tree"
  VERBATIM)
add_library(demix_build_info build_info.cpp)
add_dependencies(demix_build_info demix_git_version)
target_include_directories(demix_build_info PUBLIC ${PROJECT_SOURCE_DIR}/src PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(demix_build_info PRIVATE demix_options OpenMP::OpenMP_CXX)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(demix_compiler "GCC ${CMAKE_CXX_COMPILER_VERSION}")
else()
  set(demix_compiler "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
endif()
if(DEMIX_SANITIZE)
  set(demix_sanitizers "address,undefined")
else()
  set(demix_sanitizers "")
endif()
if(DEMIX_NATIVE AND NOT DEMIX_SANITIZE)
  set(demix_native 1)
else()
  set(demix_native 0)
endif()
if(DEMIX_PYTHON)
  set(demix_python 1)
else()
  set(demix_python 0)
endif()
target_compile_definitions(demix_build_info PRIVATE DEMIX_VERSION="${PROJECT_VERSION}"
  DEMIX_COMPILER="${demix_compiler}" DEMIX_BUILD_TYPE="$<CONFIG>" DEMIX_OPENMP_VERSION="${OpenMP_CXX_VERSION}"
  DEMIX_SANITIZERS="${demix_sanitizers}" DEMIX_NATIVE_TUNING=${demix_native} DEMIX_PYTHON_MODULE=${demix_python})
