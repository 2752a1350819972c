demix_test(test_run_config SOURCES test_run_config.cpp LABELS unit LIBS demix_io)
target_compile_definitions(test_run_config PRIVATE DEMIX_BINARY="${PROJECT_BINARY_DIR}/demix")
add_dependencies(test_run_config demix)
demix_test(test_chute_builder SOURCES test_chute_builder.cpp LABELS validation)
