#include "demix/core/build_info.hpp"

#include "demix_git_version.hpp"  // generated at every build by cmake/git_version.cmake

// The rest comes from CMake as compile definitions (src/demix/core/CMakeLists.txt), except what
// the compiler itself says about the code it generates for this file, which has the flags of
// every demix library (demix_options).
#ifndef DEMIX_VERSION
#error "DEMIX_VERSION must come from CMake's PROJECT_VERSION"
#endif

namespace demix {
namespace {

const char* yes_no(bool b) { return b ? "yes" : "no"; }

BuildInfo make_build_info() {
  BuildInfo info;
  info.version = DEMIX_VERSION;
  info.commit = DEMIX_GIT_COMMIT;
  info.modified = DEMIX_GIT_MODIFIED != 0;
  info.compiler = DEMIX_COMPILER;
  info.build_type = DEMIX_BUILD_TYPE;
#ifdef _OPENMP
  info.openmp = DEMIX_OPENMP_VERSION;
  info.openmp_date = _OPENMP;
#endif
#ifdef __AVX512F__
  info.avx512 = true;
#endif
#ifdef __AVX2__
  info.avx2 = true;
#endif
  info.native = DEMIX_NATIVE_TUNING != 0;
  info.sanitizers = DEMIX_SANITIZERS;
  info.python = DEMIX_PYTHON_MODULE != 0;
  info.mpi = false;
  return info;
}

}  // namespace

const BuildInfo& build_info() {
  static const BuildInfo info = make_build_info();
  return info;
}

std::string build_info_text(const BuildInfo& info) {
  std::string s = "demix " + info.version + "\n";
  s += "commit " + info.commit + (info.modified ? " (modified)" : "") + "\n";
  s += "compiler " + info.compiler + "\n";
  s += "build type " + info.build_type + "\n";
  if (info.openmp_date != 0) {
    s += "OpenMP " + info.openmp + " (_OPENMP " + std::to_string(info.openmp_date) + ")\n";
  } else {
    s += "OpenMP no\n";
  }
  s += std::string("AVX-512 ") + yes_no(info.avx512) + "\n";
  s += std::string("AVX2 ") + yes_no(info.avx2) + "\n";
  s += std::string("native tuning ") + (info.native ? "yes (-march=native)" : "no") + "\n";
  s += "sanitizers " + (info.sanitizers.empty() ? std::string("no") : info.sanitizers) + "\n";
  s += std::string("Python module ") + yes_no(info.python) + "\n";
  s += std::string("MPI ") + yes_no(info.mpi);
  return s;
}

}  // namespace demix
