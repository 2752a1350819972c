# Continuum segregation models [7.1]-[7.3], [6.22]: analytic and conservation checks.
demix_test(test_continuum_1d SOURCES test_model1d.cpp LABELS unit LIBS demix_continuum)
demix_test(test_continuum_fit SOURCES test_fit.cpp LABELS unit LIBS demix_continuum)
demix_test(test_continuum_2d SOURCES test_model2d.cpp LABELS unit LIBS demix_continuum)
