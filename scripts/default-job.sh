#!/usr/bin/env bash
# The default job: a short run of the quick chute example (examples/quick/chute.toml) into
# runs/quick-chute, printing its progress; outputs: thermo.csv, snapshots.h5 (+ .xdmf), config.
set -euo pipefail
cd "$(dirname "$0")/.."
rm -rf runs/quick-chute
./build/demix run examples/quick/chute.toml --out runs/quick-chute
echo "default job finished: outputs in runs/quick-chute/"
ls -l runs/quick-chute
