# demix_core: what every other library shares — particles, materials, vectors, the errors that
# reach the user (error.hpp), atomic file writes (atomic_file.hpp), the JSON number helper
# (json.hpp) and name <-> enum tables (enum_names.hpp).
add_library(demix_core
  particles.cpp
  material.cpp
  atomic_file.cpp
  csv.cpp
)
target_include_directories(demix_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(demix_core PUBLIC demix_options nlohmann_json::nlohmann_json PRIVATE fmt::fmt OpenMP::OpenMP_CXX)
