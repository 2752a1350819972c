# demix_io: the files of a run — run files (TOML) into a RunConfig and the system it describes,
# snapshots (HDF5 segments + index + XDMF), checkpoints, thermo.csv, phases.json, LAMMPS dumps.
add_library(demix_io
  toml_reader.cpp
  run_config.cpp
  snapshot_writer.cpp
  checkpoint.cpp
  thermo_log.cpp
  lammps_dump_writer.cpp
  phases.cpp
)
target_include_directories(demix_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_io PUBLIC demix_scenario tomlplusplus::tomlplusplus PRIVATE demix_hdf5 fmt::fmt nlohmann_json::nlohmann_json)
