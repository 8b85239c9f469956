#!/usr/bin/env bash
# Makes a Python venv and installs Pinocchio from PyPI into it (package `pin`, the version the
# committed fixtures under crates/denoc/tests/data/pinocchio were made with).
#
#   scripts/pinocchio/setup.sh                 venv in target/pinocchio/venv
#   PIN_VENV=/some/dir scripts/pinocchio/setup.sh
#
# `pin[build]` also brings the header-only C++ dependencies (Eigen, urdfdom headers, ...) that
# bench.cpp needs; the wheel itself holds Pinocchio's headers and its shared libraries, all under
# <site-packages>/cmeel.prefix (print it with `scripts/pinocchio/env.sh prefix`).
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
. "$HERE/env.sh"
PIN_VERSION=4.1.0
if [ ! -x "$PIN_VENV/bin/python" ]; then
  mkdir -p "$(dirname "$PIN_VENV")"
  python3 -m venv "$PIN_VENV"
fi
"$PIN_VENV/bin/pip" install -q --upgrade pip
"$PIN_VENV/bin/pip" install -q "pin[build]==$PIN_VERSION" "numpy<3"
"$PIN_VENV/bin/python" -c 'import pinocchio; print("pinocchio", pinocchio.__version__)'
echo "C++ prefix: $(pin_prefix)"
