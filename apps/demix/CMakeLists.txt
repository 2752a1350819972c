add_executable(demix
  main.cpp
  cmd_params.cpp
  cmd_collide.cpp
  cmd_image.cpp
  cmd_image_views.cpp
  cmd_bench.cpp
  cmd_run.cpp
  cmd_continuum.cpp
  cmd_analyze.cpp
  cmd_analyze_derived.cpp
  analyze_input.cpp
)
target_link_libraries(demix PRIVATE demix_dem demix_scenario demix_io demix_run demix_imaging demix_continuum demix_analysis tomlplusplus::tomlplusplus CLI11::CLI11 nlohmann_json::nlohmann_json)
# The command lives at build/demix, as the README promises.
set_target_properties(demix PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
