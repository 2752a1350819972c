# demix_continuum: continuum segregation models [6.16], [6.22], [7.1]-[7.3] — the conservative
# finite-volume solvers (1-D kinetic-stress model, 2-D combined model) and the least-squares fit;
# the `demix continuum` subcommands as library calls: their options and TOML configurations
# (option_file, config_1d, config_2d), their numbers and output files (commands_1d, commands_2d,
# fit_json).
add_library(demix_continuum
  fv.cpp
  model1d.cpp
  bootstrap.cpp
  fit.cpp
  fit2d.cpp
  model2d.cpp
  projection.cpp
  option_file.cpp
  config_1d.cpp
  config_2d.cpp
  fit_json.cpp
  commands_1d.cpp
  commands_2d.cpp
)
target_include_directories(demix_continuum PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_continuum PUBLIC demix_core demix_options demix_toml Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE demix_fit fmt::fmt)
