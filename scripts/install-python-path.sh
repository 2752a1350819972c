#!/usr/bin/env bash
# Makes `import demix` work in Debian's /usr/bin/python3 without PYTHONPATH: writes demix.pth
# (one line, the absolute path of the built package's folder) into the interpreter's site
# directory. Idempotent; needs write access there (root, or sudo). Undo: delete the file it names.
# Usage: scripts/install-python-path.sh BUILD_DIR/python
set -euo pipefail
pkg=$(cd "${1:?usage: install-python-path.sh BUILD_DIR/python}" && pwd)
[ -d "$pkg/demix" ] || { echo "install-python-path: $pkg/demix does not exist (build first)" >&2; exit 2; }
site=$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO mkdir -p "$site"
echo "$pkg" | $SUDO tee "$site/demix.pth" > /dev/null
echo "install-python-path: $site/demix.pth -> $pkg"
/usr/bin/python3 -c 'import demix; print("import demix:", demix.__file__)'
