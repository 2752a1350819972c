# demix_hdf5: the HDF5 helpers shared by the libraries that read or write HDF5 files (header only):
# hdf5_util.hpp. Linking it gives the HDF5 C library and its headers (as system headers).
add_library(demix_hdf5 INTERFACE)
target_include_directories(demix_hdf5 INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(demix_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(demix_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
