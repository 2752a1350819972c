demix_test(test_contact_params SOURCES test_contact_params.cpp LABELS unit)
