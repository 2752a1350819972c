#!/usr/bin/env bash
# Bit-for-bit comparison of two demix binaries on short runs of the quick examples.
#
#   scripts/compare_builds.sh OLD_DEMIX NEW_DEMIX [WORK_DIR]
#
# Each case runs with both binaries from the same run file and compares, bit for bit: thermo.csv
# (without its wall-clock speed column), phases.json, every checkpoint (positions, velocities,
# spins, forces, torques, springs, wall state: h5diff without tolerance) and every snapshot segment. A restructuring of the engine that
# claims "results unchanged" must pass this. Cases: the quick chute with velocity Verlet on 1 and
# 2 threads and with RK4; the circular split-bottom sector (rotating walls, glued layers, sector
# faces, fill and settling) on 1 and 2 threads; the parallel split-bottom cell (moving halves).
# Exit code 0: every case identical; 1: a difference (printed); 2: bad usage.
set -uo pipefail
if [ $# -lt 2 ] || [ ! -x "$1" ] || [ ! -x "$2" ]; then
  echo "usage: $0 OLD_DEMIX NEW_DEMIX [WORK_DIR] (both must be executables)" >&2
  exit 2
fi
old=$(realpath "$1")
new=$(realpath "$2")
work=${3:-$(mktemp -d /tmp/demix-compare.XXXXXX)}
mkdir -p "$work"
root=$(cd "$(dirname "$0")/.." && pwd)
export OMP_WAIT_POLICY=passive

# name | example | sed edits of the run file
cases=(
  "chute_vv_t2|quick/chute.toml|s/^duration = .*/duration = 0.03/;s/^snapshot_interval = .*/snapshot_interval = 0.01/"
  "chute_vv_t1|quick/chute.toml|s/^duration = .*/duration = 0.02/;s/^threads = .*/threads = 1/"
  "chute_rk4_t2|quick/chute.toml|s/^duration = .*/duration = 0.01/;s/^integrator = .*/integrator = \"rk4\"/"
  "circular_t1|quick/circular_split_bottom.toml|s/^duration = .*/duration = 0.05/;s/^snapshot_interval = .*/snapshot_interval = 0.02/"
  "circular_t2|quick/circular_split_bottom.toml|s/^duration = .*/duration = 0.03/;s/^threads = .*/threads = 2/"
  "parallel_t2|quick/parallel_split_bottom.toml|s/^duration = .*/duration = 0.01/;s/^threads = .*/threads = 2/"
)

status=0
for c in "${cases[@]}"; do
  IFS='|' read -r name example edits <<<"$c"
  sed -e "$edits" "$root/examples/$example" >"$work/$name.toml"
  for which in old new; do
    bin=$old
    [ $which = new ] && bin=$new
    rm -rf "${work:?}/$name.$which"
    "$bin" run "$work/$name.toml" --out "$work/$name.$which" --quiet >"$work/$name.$which.log" 2>&1
    rc=$?
    if [ $rc -ne 0 ]; then
      echo "$name: the $which binary failed (exit $rc), see $work/$name.$which.log"
      status=1
      continue 2
    fi
  done
  same=1
  # thermo.csv without its wall-clock column (particle_steps_per_second)
  for which in old new; do
    awk -F, 'NR == 1 { for (k = 1; k <= NF; ++k) if ($k == "particle_steps_per_second") skip = k }
             { out = ""; for (k = 1; k <= NF; ++k) if (k != skip) out = out (out == "" ? "" : ",") $k; print out }' \
      "$work/$name.$which/thermo.csv" >"$work/$name.$which.thermo"
  done
  cmp -s "$work/$name.old.thermo" "$work/$name.new.thermo" || { echo "$name: thermo.csv differs"; same=0; }
  cmp -s "$work/$name.old/phases.json" "$work/$name.new/phases.json" || { echo "$name: phases.json differs"; same=0; }
  for h in $(cd "$work/$name.old" && ls checkpoints/*.h5 snapshots/*.h5 2>/dev/null); do
    if [ ! -f "$work/$name.new/$h" ]; then
      echo "$name: $h missing from the new run"
      same=0
    elif ! h5diff -q "$work/$name.old/$h" "$work/$name.new/$h" >/dev/null 2>&1; then
      echo "$name: $h differs:"
      h5diff -r "$work/$name.old/$h" "$work/$name.new/$h" 2>&1 | head -8
      same=0
    fi
  done
  if [ $same = 1 ]; then
    steps=$(tail -1 "$work/$name.old/thermo.csv" | cut -d, -f2)
    echo "$name: identical (to step $steps)"
  else
    status=1
  fi
done
exit $status
