# Continuum segregation models [7.1]-[7.3], [6.22]: analytic and conservation checks.
demix_test(test_continuum_1d SOURCES test_model1d.cpp LABELS unit LIBS demix_continuum)
demix_test(test_continuum_fit SOURCES test_fit.cpp LABELS unit LIBS demix_continuum)
demix_test(test_continuum_2d SOURCES test_model2d.cpp LABELS unit LIBS demix_continuum)
# The command reports bad input with the option, the value and what is allowed (exit code 2).
add_test(NAME continuum_cli_bad_width
  COMMAND demix continuum solve --width -1 --cells 10 --rho 1500 --sigma-k-exp 5 60 --q 0.01 --D 1e-5
          --steady --out ${CMAKE_CURRENT_BINARY_DIR}/bad.csv)
set_tests_properties(continuum_cli_bad_width PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "demix: error: --width -1: must be > 0")
add_test(NAME continuum_cli_missing_t_end
  COMMAND demix continuum solve --width 0.06 --cells 10 --rho 1500 --sigma-k-exp 5 60 --q 0.01 --D 1e-5
          --out ${CMAKE_CURRENT_BINARY_DIR}/bad.csv)
set_tests_properties(continuum_cli_missing_t_end PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "--t-end is required")
# The command end to end: the options and their TOML form reach the library, bad input exits 2.
demix_test(test_continuum_cli SOURCES test_cli.cpp LABELS unit LIBS demix_continuum nlohmann_json::nlohmann_json)
target_compile_definitions(test_continuum_cli PRIVATE DEMIX_BIN="$<TARGET_FILE:demix>")
add_dependencies(test_continuum_cli demix)
# The subcommands through the library: fit from an analyze --window map, solve2d on analyze
# profiles and grids (projected flows, shear mobility), fit2d; the configurations' checks.
demix_test(test_continuum_commands SOURCES test_commands.cpp LABELS unit LIBS demix_continuum)
demix_test(test_continuum_config SOURCES test_config.cpp LABELS unit LIBS demix_continuum)
# Projection of a (DEM) mean flow onto a discretely divergence-free field with no wall flux.
demix_test(test_continuum_projection SOURCES test_projection.cpp LABELS unit LIBS demix_continuum)
# Moving-block bootstrap of the fit: coverage with AR(1)-correlated residuals.
demix_test(test_continuum_bootstrap SOURCES test_bootstrap.cpp LABELS unit LIBS demix_continuum)
# Fit of the 2-D model (q, D, s_g) to a synthetic r-z map.
demix_test(test_continuum_fit2d SOURCES test_fit2d.cpp LABELS unit LIBS demix_continuum)
# The bootstrap of fit and fit2d defaults to 50 replicates (200 made `continuum fit` 30x slower).
add_test(NAME continuum_cli_fit_bootstrap_default COMMAND demix continuum fit --help)
set_tests_properties(continuum_cli_fit_bootstrap_default PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "--bootstrap INT [^\n]*\\(default 50; 0: off\\)")
add_test(NAME continuum_cli_fit2d_bootstrap_default COMMAND demix continuum fit2d --help)
set_tests_properties(continuum_cli_fit2d_bootstrap_default PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "--bootstrap INT [^\n]*\\(default 50; 0: off\\)")
