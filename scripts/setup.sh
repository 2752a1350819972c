#!/usr/bin/env bash
# First command for a new user: installs the Debian packages, builds the Release tree in build/
# and runs the default job (the quick chute example) into runs/quick-chute.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
bash scripts/default-job.sh
