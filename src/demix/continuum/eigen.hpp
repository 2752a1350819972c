#pragma once
// Eigen's sparse and dense headers, included with GCC's -Wmaybe-uninitialized silenced: GCC 12
// reports a false positive inside its own AVX-512 intrinsics (`__m512d __Y = __Y;`) when Eigen's
// vectorised kernels are inlined with -march=native. The suppression covers these headers only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>  // first inclusion inside the suppressed region
#endif

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
