# bench/run: the N-scaling table and plot from synthetic tables, and its input errors (exit 2).
add_test(NAME bench_run_scaling_table_and_errors
         COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_run.py)
set_tests_properties(bench_run_scaling_table_and_errors PROPERTIES LABELS unit)
