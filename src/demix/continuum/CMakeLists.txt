# demix_continuum: continuum segregation models [6.16], [6.22], [7.1]-[7.3] — the conservative
# finite-volume solvers (1-D kinetic-stress model, 2-D combined model) and the least-squares fit.
add_library(demix_continuum
  fv.cpp
  model1d.cpp
  bootstrap.cpp
  fit.cpp
  fit2d.cpp
  model2d.cpp
  projection.cpp
)
target_include_directories(demix_continuum PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_continuum PUBLIC demix_core demix_options Eigen3::Eigen PRIVATE demix_fit fmt::fmt)
