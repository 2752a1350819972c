# The command line as a library (every subcommand, the reading of analysis inputs and the
# profile requests), shared by the `demix` executable and the Python module (python/).
add_library(demix_cli STATIC
  cli.cpp
  cmd_params.cpp
  cmd_collide.cpp
  cmd_image.cpp
  cmd_image_views.cpp
  cmd_bench.cpp
  cmd_run.cpp
  cmd_continuum.cpp
  cmd_analyze.cpp
  cmd_analyze_derived.cpp
  cmd_report.cpp
  analyze_input.cpp
  profile_request.cpp
)
target_include_directories(demix_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(demix_cli PUBLIC demix_dem demix_scenario demix_io demix_run demix_imaging demix_continuum
                      demix_analysis demix_build_info tomlplusplus::tomlplusplus CLI11::CLI11 nlohmann_json::nlohmann_json)

if(DEMIX_PYTHON)
  target_compile_definitions(demix_cli PRIVATE DEMIX_PYTHON_PACKAGE_DIR="${PROJECT_BINARY_DIR}/python"
                             DEMIX_PYTHON_EXECUTABLE="${Python_EXECUTABLE}")
endif()

add_executable(demix main.cpp)
target_link_libraries(demix PRIVATE demix_cli)
# The command lives at build/demix, as the README promises.
set_target_properties(demix PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
