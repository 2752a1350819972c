# Analysis (docs/analysis.md): partial volumes, fields [3.16]-[3.22], stresses [6.23]-[6.25],
# readers of ours / LAMMPS / LIGGGHTS files, and the `demix analyze` command.
demix_test(test_analysis_bins SOURCES test_bins.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_fields SOURCES test_fields.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_stress SOURCES test_stress.cpp LABELS unit LIBS demix_analysis)
demix_test(test_analysis_readers SOURCES test_readers.cpp LABELS unit LIBS demix_analysis)
