# demix_scenario: the systems demix simulates, built into a Simulation — random packing, the
# vertical chute [§2.4], the parallel and circular split-bottom cells and their fill [§2.5], and
# the reference chute workload of `demix bench`.
add_library(demix_scenario
  packing.cpp
  chute.cpp
  split_bottom.cpp
  filling.cpp
  reference_chute.cpp
)
target_include_directories(demix_scenario PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_scenario PUBLIC demix_dem PRIVATE fmt::fmt)
