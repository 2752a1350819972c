# Analysis (docs/analysis.md): partial volumes, fields [3.16]-[3.22], stresses [6.23]-[6.25],
# readers of ours / LAMMPS / LIGGGHTS files, and the `demix analyze` command.
demix_test(test_analysis_bins SOURCES test_bins.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_fields SOURCES test_fields.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_stress SOURCES test_stress.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_readers SOURCES test_readers.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_windows SOURCES test_windows.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_cells SOURCES test_cells.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_rheology SOURCES test_rheology.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_polar SOURCES test_polar.cpp LABELS unit LIBS demix_analysis)
# Test 4 of issue 4: a granular column settled by Debian's LAMMPS in the test itself.
find_program(DEMIX_LMP lmp)
if(DEMIX_LMP)
  demix_test(test_analysis_lammps SOURCES test_lammps.cpp LABELS validation LIBS demix_analysis demix_io)
  target_include_directories(test_analysis_lammps SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(test_analysis_lammps PRIVATE ${HDF5_C_LIBRARIES})
  target_compile_definitions(test_analysis_lammps PRIVATE DEMIX_LMP="${DEMIX_LMP}" DEMIX_BIN="$<TARGET_FILE:demix>"
    DEMIX_LAMMPS_INPUT="${CMAKE_CURRENT_SOURCE_DIR}/in.column.lmp")
  add_dependencies(test_analysis_lammps demix)
else()
  message(WARNING "lmp (Debian package lammps) not found: test_analysis_lammps is not built")
endif()
demix_test(test_analysis_cli SOURCES test_cli.cpp LABELS unit LIBS demix_test_cli)
target_compile_definitions(test_analysis_cli PRIVATE DEMIX_BIN="$<TARGET_FILE:demix>")
add_dependencies(test_analysis_cli demix)
demix_test(test_analysis_cli_fields SOURCES test_cli_fields.cpp LABELS unit LIBS demix_test_cli)
target_compile_definitions(test_analysis_cli_fields PRIVATE DEMIX_BIN="$<TARGET_FILE:demix>")
add_dependencies(test_analysis_cli_fields demix)
# Derived results (SPEC §3.3-3.4): contact clusters, segregation index and its fits, shear-band
# erf fit [2.1]/[2.2], kinetic-theory prediction [4.1]-[4.14], and the `demix analyze` subcommands.
demix_test(test_analysis_clusters SOURCES test_clusters.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_segregation_index SOURCES test_segregation_index.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_shear_band SOURCES test_shear_band.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_kinetic_theory SOURCES test_kinetic_theory.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_cli_derived SOURCES test_cli_derived.cpp LABELS unit LIBS demix_test_cli nlohmann_json::nlohmann_json)
target_compile_definitions(test_analysis_cli_derived PRIVATE DEMIX_BIN="$<TARGET_FILE:demix>")
add_dependencies(test_analysis_cli_derived demix)
demix_test(test_analysis_sector SOURCES test_sector.cpp LABELS unit LIBS demix_io demix_test_cli)
target_compile_definitions(test_analysis_sector PRIVATE DEMIX_BIN="$<TARGET_FILE:demix>")
add_dependencies(test_analysis_sector demix)
# Profile fits (Figs 6.5, 6.10, 7.1): the models, their verdicts and `demix analyze profile-fit`.
demix_test(test_analysis_profile_fits SOURCES test_profile_fits.cpp LABELS unit
  LIBS demix_analysis demix_test_cli nlohmann_json::nlohmann_json)
target_compile_definitions(test_analysis_profile_fits PRIVATE DEMIX_BIN="$<TARGET_FILE:demix>")
add_dependencies(test_analysis_profile_fits demix)
# Regions and fluxes (SPEC §3.3; Figs 4.8, 4.17, 5.7): `analyze regions` on a lattice of known fluxes.
demix_test(test_analysis_regions SOURCES test_regions.cpp LABELS unit LIBS demix_analysis)
