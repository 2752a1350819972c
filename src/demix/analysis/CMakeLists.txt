# demix_analysis: from particle files (ours, LAMMPS, LIGGGHTS) to the fields [3.16]-[3.22],
# stresses [6.23]-[6.25] and coordination number of SPEC §3, and the derived results of §3.3-3.4:
# contact clusters, segregation index and its fits, shear-band erf fit [2.1]/[2.2], kinetic-theory
# prediction [4.1]-[4.14] (docs/analysis.md); the `demix analyze clusters|index|erf|kinetic`
# subcommands as library calls (derived_commands.hpp).
add_library(demix_analysis
  read_snapshots.cpp
  read_lammps.cpp
  bins.cpp
  profiles.cpp
  momentum_balance.cpp
  profile_table.cpp
  profile_fits.cpp
  curve_fit.cpp
  clusters.cpp
  segregation_index.cpp
  shear_band.cpp
  kinetic_theory.cpp
  bins_option.cpp
  fit_json.cpp
  index_command.cpp
  erf_command.cpp
  kinetic_command.cpp
  regions_command.cpp
)
target_include_directories(demix_analysis PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_analysis PUBLIC demix_core demix_options demix_fit nlohmann_json::nlohmann_json PRIVATE demix_hdf5 fmt::fmt Eigen3::Eigen)
# GCC 12 reports false "may be used uninitialized" inside Eigen's AVX-512 kernels at -O3
# -march=native (as in demix_imaging); the Eigen users only.
set_source_files_properties(curve_fit.cpp segregation_index.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
