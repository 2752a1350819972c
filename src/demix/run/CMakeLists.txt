# demix_run: `demix run` and `demix resume` — the run loop that keeps a run directory readable at
# every moment (checkpoints, publication of the outputs, signals) and the health checks of a run.
add_library(demix_run
  runner.cpp
  health.cpp
)
target_include_directories(demix_run PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_run PUBLIC demix_io PRIVATE fmt::fmt)
