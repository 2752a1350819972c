#!/usr/bin/env bash
# The test command: builds with warnings as errors and runs every test except those labelled
# "slow" (run those with: ctest --test-dir build-tests -L slow).
#   scripts/test.sh              Release build in build-tests/
#   scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDEMIX_WERROR=ON -DDEMIX_SANITIZE=ON
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  dir=build-tests
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDEMIX_WERROR=ON
fi
cmake --build "$dir" -j"$jobs"
ctest --test-dir "$dir" -LE slow -j"$jobs" --output-on-failure --timeout 900
