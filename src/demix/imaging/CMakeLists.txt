# demix_imaging: experiment image analysis (calibration, radial profiles, shear-band purging fit)
# and top-view rendering of simulation snapshots.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs video)
add_library(demix_imaging
  frames.cpp
  calibration.cpp
  purging_fit.cpp
  analysis.cpp
  render.cpp
  field_map.cpp
  surface_flow.cpp
  band_overlay.cpp
  synthetic.cpp
)
target_include_directories(demix_imaging PUBLIC ${PROJECT_SOURCE_DIR}/src)
# OpenCV headers are not written for our warning flags: include them as system headers (HDF5's
# come so from demix_hdf5).
target_include_directories(demix_imaging SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(demix_imaging
  PUBLIC demix_core demix_options ${OpenCV_LIBS}
  PRIVATE demix_fit demix_analysis demix_hdf5 Eigen3::Eigen nlohmann_json::nlohmann_json)
# GCC 12 reports false "may be used uninitialized" inside Eigen's AVX-512 kernels (inlined from
# the compiler's own intrinsics headers) at -O3 -march=native; the Eigen users only.
set_source_files_properties(calibration.cpp purging_fit.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
