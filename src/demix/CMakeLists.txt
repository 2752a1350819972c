# The libraries, one per folder (docs/design.md, "Modules"), from the bottom up; none depends on
# one above it.
add_subdirectory(core)
add_subdirectory(hdf5)

# demix_dem: the particle engine — contact laws and the two-particle collision, boundaries,
# neighbour search, stepping (contact/, boundary/, neighbor/, engine/).
add_library(demix_dem
  contact/contact_model.cpp
  contact/presets.cpp
  contact/restitution.cpp
  contact/time_step.cpp
  contact/collision.cpp
  boundary/motion.cpp
  boundary/periodic.cpp
  boundary/walls.cpp
  boundary/wall_list.cpp
  neighbor/verlet_list.cpp
  engine/simulation.cpp
  engine/force_region.cpp
  engine/integrate_verlet.cpp
  engine/integrate_rk4.cpp
  engine/prescribed_motion.cpp
  engine/rebuild.cpp
  engine/diagnostics.cpp
  engine/contact_history.cpp
  engine/thread_ranges.cpp
)
target_include_directories(demix_dem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_dem PUBLIC demix_core demix_options fmt::fmt OpenMP::OpenMP_CXX)

add_subdirectory(scenario)
add_subdirectory(io)
add_subdirectory(run)
add_subdirectory(fit)
add_subdirectory(continuum)
add_subdirectory(imaging)
add_subdirectory(analysis)
