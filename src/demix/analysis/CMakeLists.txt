# demix_analysis: from particle files (ours, LAMMPS, LIGGGHTS) to the fields [3.16]-[3.22],
# stresses [6.23]-[6.25] and coordination number of SPEC §3, and the derived results of §3.3-3.4:
# contact clusters, segregation index and its fits, shear-band erf fit [2.1]/[2.2], kinetic-theory
# prediction [4.1]-[4.14] (docs/analysis.md).
add_library(demix_analysis
  read_snapshots.cpp
  read_lammps.cpp
  bins.cpp
  profiles.cpp
  curve_fit.cpp
  clusters.cpp
  segregation_index.cpp
  shear_band.cpp
  kinetic_theory.cpp
)
target_include_directories(demix_analysis PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_analysis PUBLIC demix_core demix_options demix_fit PRIVATE demix_hdf5 fmt::fmt Eigen3::Eigen)
# GCC 12 reports false "may be used uninitialized" inside Eigen's AVX-512 kernels at -O3
# -march=native (as in demix_imaging); the Eigen users only.
set_source_files_properties(curve_fit.cpp segregation_index.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
