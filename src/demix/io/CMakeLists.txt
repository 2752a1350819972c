# demix_io: the files of a run — run files (TOML) into a RunConfig and the system it describes,
# snapshots (HDF5 segments + index + XDMF), checkpoints, thermo.csv, phases.json, LAMMPS dumps.
# demix_toml: the strict TOML reader (io/toml_reader.hpp), shared by the run files and the
# continuum configurations without pulling in the engine.
add_library(demix_toml toml_reader.cpp)
target_include_directories(demix_toml PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_toml PUBLIC demix_core demix_options tomlplusplus::tomlplusplus PRIVATE fmt::fmt)

add_library(demix_io
  run_config.cpp
  snapshot_writer.cpp
  checkpoint.cpp
  thermo_log.cpp
  lammps_dump_writer.cpp
  phases.cpp
)
target_include_directories(demix_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_io PUBLIC demix_scenario demix_toml PRIVATE demix_hdf5 fmt::fmt nlohmann_json::nlohmann_json)
