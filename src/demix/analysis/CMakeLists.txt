# demix_analysis: from particle files (ours, LAMMPS, LIGGGHTS) to the fields [3.16]-[3.22],
# stresses [6.23]-[6.25] and coordination number of SPEC §3 (docs/analysis.md).
add_library(demix_analysis
  read_snapshots.cpp
  read_lammps.cpp
  bins.cpp
  profiles.cpp
)
target_include_directories(demix_analysis PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(demix_analysis SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(demix_analysis PUBLIC demix_options PRIVATE fmt::fmt ${HDF5_C_LIBRARIES})
