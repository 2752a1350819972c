demix_test(test_run_config SOURCES test_run_config.cpp LABELS unit LIBS demix_io demix_test_cli)
target_compile_definitions(test_run_config PRIVATE DEMIX_BINARY="${PROJECT_BINARY_DIR}/demix")
add_dependencies(test_run_config demix)
demix_test(test_chute_builder SOURCES test_chute_builder.cpp LABELS validation LIBS demix_scenario)
demix_test(test_split_bottom SOURCES test_split_bottom.cpp LABELS validation LIBS demix_scenario)
demix_test(test_examples SOURCES test_examples.cpp LABELS unit LIBS demix_run)
target_compile_definitions(test_examples PRIVATE DEMIX_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
demix_test(test_chute_flow SOURCES test_chute_flow.cpp LABELS slow LIBS demix_scenario)
demix_test(test_split_bottom_run SOURCES test_split_bottom_run.cpp LABELS validation LIBS demix_run)
demix_test(test_cli_errors SOURCES test_cli_errors.cpp LABELS unit)
target_compile_definitions(test_cli_errors PRIVATE DEMIX_BINARY="${PROJECT_BINARY_DIR}/demix")
add_dependencies(test_cli_errors demix)
demix_test(test_lammps_dump SOURCES test_lammps_dump.cpp LABELS unit LIBS demix_io demix_analysis)
# Test 3 of the scenarios issue: stop + resume equals one run, bit for bit, for every scenario.
demix_test(test_restart_runs SOURCES test_restart_runs.cpp LABELS validation LIBS demix_run demix_analysis)
target_compile_definitions(test_restart_runs PRIVATE DEMIX_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
# Test 4: SIGKILL at random moments, SIGTERM; drives the binary.
demix_test(test_kill_resume SOURCES test_kill_resume.cpp LABELS validation LIBS demix_run demix_analysis)
target_compile_definitions(test_kill_resume PRIVATE DEMIX_BINARY="$<TARGET_FILE:demix>")
add_dependencies(test_kill_resume demix)
demix_test(test_health SOURCES test_health.cpp LABELS unit LIBS demix_run)
target_compile_definitions(test_health PRIVATE DEMIX_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
demix_test(test_checkpoint_guard SOURCES test_checkpoint_guard.cpp LABELS unit LIBS demix_run ${HDF5_C_LIBRARIES})
target_include_directories(test_checkpoint_guard SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_checkpoint_guard PRIVATE DEMIX_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
# The phases of a run (phases.json) and the default analysis window (the sheared part).
demix_test(test_phases SOURCES test_phases.cpp LABELS validation LIBS demix_run demix_analysis demix_test_cli)
target_compile_definitions(test_phases PRIVATE DEMIX_BINARY="$<TARGET_FILE:demix>")
add_dependencies(test_phases demix)
# The soft parallel cell at V_s = 0.05 m/s that glued beads reaching across the split made abort, shortened.
demix_test(test_split_bottom_soft SOURCES test_split_bottom_soft.cpp LABELS slow LIBS demix_scenario)
# `demix --version` and build_info() (the commit, compiler, options), and the script that reads
# the commit at every build (cmake/git_version.cmake) on scratch repositories.
demix_test(test_version SOURCES test_version.cpp LABELS unit LIBS demix_build_info demix_test_cli)
if(DEMIX_SANITIZE)
  set(expected_sanitizers "address,undefined")
else()
  set(expected_sanitizers "no")
endif()
if(DEMIX_PYTHON)
  set(expected_python "yes")
else()
  set(expected_python "no")
endif()
target_compile_definitions(test_version PRIVATE DEMIX_BINARY="$<TARGET_FILE:demix>"
  DEMIX_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DEMIX_CMAKE_COMMAND="${CMAKE_COMMAND}"
  DEMIX_GIT_VERSION_SCRIPT="${PROJECT_SOURCE_DIR}/cmake/git_version.cmake"
  DEMIX_EXPECTED_VERSION="${PROJECT_VERSION}" DEMIX_EXPECTED_BUILD_TYPE="$<CONFIG>"
  DEMIX_EXPECTED_OPENMP="${OpenMP_CXX_VERSION}" DEMIX_EXPECTED_SANITIZERS="${expected_sanitizers}"
  DEMIX_EXPECTED_PYTHON="${expected_python}")
add_dependencies(test_version demix)
