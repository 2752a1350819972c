# demix_dem: the particle engine (core data, contact laws, boundaries, neighbour search, stepping).
add_library(demix_dem
  core/particles.cpp
  core/material.cpp
  contact/contact_model.cpp
  contact/presets.cpp
  contact/restitution.cpp
  contact/time_step.cpp
  boundary/motion.cpp
  boundary/periodic.cpp
  boundary/walls.cpp
  boundary/wall_list.cpp
  neighbor/verlet_list.cpp
  engine/simulation.cpp
  engine/force_region.cpp
  engine/integrate_verlet.cpp
  engine/integrate_rk4.cpp
  engine/prescribed_motion.cpp
  engine/rebuild.cpp
  engine/diagnostics.cpp
  engine/contact_history.cpp
  engine/thread_ranges.cpp
  tools/collision.cpp
  scenario/packing.cpp
  scenario/chute.cpp
  scenario/split_bottom.cpp
  scenario/filling.cpp
  tools/reference_chute.cpp
)
target_include_directories(demix_dem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_dem PUBLIC demix_options fmt::fmt OpenMP::OpenMP_CXX)

# demix_toml: the strict TOML reader (io/toml_reader.hpp), shared by the run files and the
# continuum configurations without pulling in the engine.
add_library(demix_toml io/toml_reader.cpp)
target_include_directories(demix_toml PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_toml PUBLIC demix_options tomlplusplus::tomlplusplus PRIVATE fmt::fmt)

# demix_io: run files (TOML), run output (HDF5 snapshots, thermo), the run loop.
add_library(demix_io
  io/run_config.cpp
  io/snapshot_writer.cpp
  io/checkpoint.cpp
  io/thermo_log.cpp
  io/lammps_dump_writer.cpp
  io/phases.cpp
  run/runner.cpp
  run/health.cpp
)
target_include_directories(demix_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(demix_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(demix_io PUBLIC demix_dem demix_toml PRIVATE ${HDF5_C_LIBRARIES} nlohmann_json::nlohmann_json)
add_subdirectory(fit)
add_subdirectory(continuum)
add_subdirectory(imaging)
add_subdirectory(analysis)
