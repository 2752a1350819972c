#!/usr/bin/env bash
# Installs every Debian 12 package demix needs (idempotent, non-interactive).
# Usage: scripts/install-deps.sh            (as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang-format-14
  libgtest-dev libgmock-dev libbenchmark-dev
  libhdf5-dev hdf5-tools
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libeigen3-dev libceres-dev
  libopencv-dev
  python3 python3-dev python3-numpy python3-h5py python3-matplotlib python3-pytest pybind11-dev
  chromium
  lammps liggghts openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
