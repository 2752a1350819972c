#!/usr/bin/env bash
# First command for a new user: installs the Debian packages, builds the Release tree in build/
# (the command build/demix and the Python package build/python/demix), makes the package
# importable by Debian's Python, and runs the default job (the quick chute example and its
# report) into runs/quick-chute.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
bash scripts/install-python-path.sh build/python
bash scripts/default-job.sh
