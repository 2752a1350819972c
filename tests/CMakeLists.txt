# Unit tests (fast, always on) and physics validations. Labels: unit, validation, and slow
# (one label per test) for long validations excluded from the default test command.
function(demix_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LABELS;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE demix_dem ${T_LIBS} GTest::gtest GTest::gtest_main)
  # Sleeping (not spinning) OpenMP waits: ctest runs tests side by side on few cores, where
  # spinning barriers of a 2-thread test make it 5-10x slower (measured on the 2-core CI machine).
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "OMP_WAIT_POLICY=passive"
                       DISCOVERY_TIMEOUT 60)
endfunction()

# Shared by the tests that run the `demix` binary (tests/support/cli.hpp).
add_library(demix_test_cli STATIC support/cli.cpp)
target_link_libraries(demix_test_cli PRIVATE demix_options)

# The sources are formatted with .clang-format (scripts/format.sh fixes them).
add_test(NAME format_check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(format_check PROPERTIES LABELS unit)

add_subdirectory(unit)
add_subdirectory(validation)
add_subdirectory(run)
add_subdirectory(continuum)
add_subdirectory(imaging)
add_subdirectory(analysis)
add_subdirectory(bench)
add_subdirectory(python)
