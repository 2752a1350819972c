# demix_hdf5: the HDF5 helpers shared by the libraries that read or write HDF5 files
# (hdf5_util.hpp: handles, the quiet-error guard, names, strings and numeric tables). Linking it
# gives the HDF5 C library and its headers (as system headers).
add_library(demix_hdf5 STATIC hdf5_util.cpp)
target_include_directories(demix_hdf5 PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(demix_hdf5 SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(demix_hdf5 PUBLIC demix_core ${HDF5_C_LIBRARIES})
