# demix_dem: the particle engine (core data, contact laws, boundaries, neighbour search, stepping).
add_library(demix_dem
  core/particles.cpp
  core/material.cpp
  contact/contact_model.cpp
  contact/presets.cpp
  contact/restitution.cpp
  contact/time_step.cpp
  boundary/motion.cpp
  boundary/periodic.cpp
  boundary/walls.cpp
  neighbor/verlet_list.cpp
  engine/simulation.cpp
  tools/collision.cpp
  scenario/packing.cpp
  scenario/chute.cpp
  tools/reference_chute.cpp
)
target_include_directories(demix_dem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_dem PUBLIC demix_options fmt::fmt OpenMP::OpenMP_CXX)
add_subdirectory(continuum)
add_subdirectory(imaging)
