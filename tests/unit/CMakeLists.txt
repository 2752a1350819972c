demix_test(test_contact_params SOURCES test_contact_params.cpp LABELS unit)
demix_test(test_time_step SOURCES test_time_step.cpp LABELS unit)
demix_test(test_neighbors SOURCES test_neighbors.cpp LABELS unit)
demix_test(test_pair_batch SOURCES test_pair_batch.cpp LABELS unit)
demix_test(test_contact_history SOURCES test_contact_history.cpp LABELS unit)
# The contact history alone: hand-over through reorders, half-list sides, sector faces.
demix_test(test_history_handover SOURCES test_history_handover.cpp LABELS unit)
demix_test(test_rebuild_check SOURCES test_rebuild_check.cpp LABELS unit)
# The engine's interface: description read-only after setup, the named changes between steps.
demix_test(test_engine_api SOURCES test_engine_api.cpp LABELS unit)
# The shared least-squares solver and verdict of every fit (src/demix/fit).
demix_test(test_fit_verdict SOURCES test_fit_verdict.cpp LABELS unit LIBS demix_fit)
# Rotations rounded product by product (core/vec3.hpp).
demix_test(test_vec3 SOURCES test_vec3.cpp LABELS unit)
# The shared helpers: atomic file writes (src/demix/core/atomic_file.hpp).
demix_test(test_atomic_file SOURCES test_atomic_file.cpp LABELS unit)
# The HDF5 quiet-error guard (src/demix/hdf5/hdf5_util.hpp).
demix_test(test_hdf5_util SOURCES test_hdf5_util.cpp LABELS unit LIBS demix_hdf5)
# The CSV module (src/demix/core/csv.hpp).
demix_test(test_csv SOURCES test_csv.cpp LABELS unit)
# JSON numbers that are not finite written as null (src/demix/core/json.hpp).
demix_test(test_json SOURCES test_json.cpp LABELS unit)
# Name <-> value tables of enumerated options (src/demix/core/enum_names.hpp).
demix_test(test_enum_names SOURCES test_enum_names.cpp LABELS unit)
