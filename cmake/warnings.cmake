# Common compile options for every demix target: warnings (errors in CI), sanitizers, tuning.
add_library(demix_options INTERFACE)
target_compile_options(demix_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(DEMIX_WERROR)
  target_compile_options(demix_options INTERFACE -Werror)
endif()
if(DEMIX_SANITIZE)
  target_compile_options(demix_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(demix_options INTERFACE -fsanitize=address,undefined)
endif()
if(DEMIX_NATIVE AND NOT DEMIX_SANITIZE)
  target_compile_options(demix_options INTERFACE -march=native)
endif()
# Floating-point results must not depend on contraction choices made differently per build:
# keep IEEE semantics (no -ffast-math) so that runs are reproducible bit for bit.
target_compile_options(demix_options INTERFACE -ffp-contract=off)
# sqrt() need not set errno and floating-point operations are assumed not to trap (nothing reads
# errno or enables FP exceptions): without these the square roots of the contact kernels are
# calls with a branch, a select over a division cannot be if-converted, and the batched pair loop
# (engine/pair_batch.hpp) does not vectorise. Neither flag changes a computed value.
target_compile_options(demix_options INTERFACE -fno-math-errno -fno-trapping-math)
