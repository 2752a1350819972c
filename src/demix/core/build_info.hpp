#pragma once
// What a demix binary was built from and how: printed by `demix --version`, and meant to be
// recorded by whatever needs to say which build produced a result (run logs).
#include <string>

namespace demix {

/// The version, source commit, compiler and options of this build.
struct BuildInfo {
  std::string version;     ///< PROJECT_VERSION of CMakeLists.txt, e.g. "0.1.0"
  std::string commit;      ///< short hash of the source tree's HEAD at build time, or "unknown"
                           ///< (git absent, or the source is not a git checkout, e.g. a tarball)
  bool modified = false;   ///< tracked files differed from that commit at build time
  std::string compiler;    ///< id and version, e.g. "GCC 12.2.0"
  std::string build_type;  ///< CMake build type, e.g. "Release"
  std::string openmp;      ///< OpenMP version CMake found, e.g. "4.5"; "" without OpenMP
  long openmp_date = 0;    ///< the compiler's _OPENMP (yyyymm of the specification); 0 without
  bool avx512 = false;     ///< the code targets AVX-512F (__AVX512F__, e.g. from -march=native)
  bool avx2 = false;       ///< the code targets AVX2 (__AVX2__)
  bool native = false;     ///< compiled with -march=native (DEMIX_NATIVE)
  std::string sanitizers;  ///< e.g. "address,undefined"; "" for none (DEMIX_SANITIZE)
  bool python = false;     ///< the Python module was built (DEMIX_PYTHON)
  bool mpi = false;        ///< demix has no MPI build (yet)
};

/// This build's information (computed once).
const BuildInfo& build_info();

/// `info` as the lines `demix --version` prints, without a final newline:
///   demix 0.1.0
///   commit 597e94e (modified)     or "commit unknown"
///   compiler GCC 12.2.0
///   build type Release
///   OpenMP 4.5 (_OPENMP 201511)
///   AVX-512 yes
///   AVX2 yes
///   native tuning yes (-march=native)
///   sanitizers no
///   Python module yes
///   MPI no
std::string build_info_text(const BuildInfo& info = build_info());

}  // namespace demix
