# The Python package against the command line, and demix report in headless Chromium (pytest under
# Debian's /usr/bin/python3). Screenshots of the reports are left in build-tests/report-screenshots.
if(DEMIX_PYTHON)
  add_test(NAME python_module
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_module PROPERTIES LABELS unit
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DEMIX_BIN=$<TARGET_FILE:demix>;OMP_WAIT_POLICY=passive;DEMIX_REPORT_SCREENSHOTS=${PROJECT_BINARY_DIR}/report-screenshots")
endif()
