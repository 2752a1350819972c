#!/usr/bin/env bash
# The default job: a short run of the quick chute example (examples/quick/chute.toml) into
# runs/quick-chute, printing its progress, then its report; outputs: thermo.csv, snapshots.h5
# (+ .xdmf), config.toml, and report/index.html (figures, key numbers; docs/report.md).
set -euo pipefail
cd "$(dirname "$0")/.."
rm -rf runs/quick-chute
./build/demix run examples/quick/chute.toml --out runs/quick-chute --report
echo "default job finished: outputs in runs/quick-chute/; open runs/quick-chute/report/index.html"
ls -l runs/quick-chute
