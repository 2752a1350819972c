add_subdirectory(core)
add_subdirectory(hdf5)

# demix_dem: the particle engine (contact laws, boundaries, neighbour search, stepping).
add_library(demix_dem
  contact/contact_model.cpp
  contact/presets.cpp
  contact/restitution.cpp
  contact/time_step.cpp
  boundary/motion.cpp
  boundary/periodic.cpp
  boundary/walls.cpp
  neighbor/verlet_list.cpp
  engine/simulation.cpp
  tools/collision.cpp
  scenario/packing.cpp
  scenario/chute.cpp
  scenario/split_bottom.cpp
  scenario/filling.cpp
  tools/reference_chute.cpp
)
target_include_directories(demix_dem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_dem PUBLIC demix_core demix_options fmt::fmt OpenMP::OpenMP_CXX)

# demix_io: run files (TOML), run output (HDF5 snapshots, thermo), the run loop.
add_library(demix_io
  io/toml_reader.cpp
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
target_link_libraries(demix_io PUBLIC demix_dem tomlplusplus::tomlplusplus PRIVATE demix_hdf5 nlohmann_json::nlohmann_json)
add_subdirectory(fit)
add_subdirectory(continuum)
add_subdirectory(imaging)
add_subdirectory(analysis)
