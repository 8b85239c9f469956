#!/usr/bin/env bash
# Times denoc's Python package beside Pinocchio's Python bindings, in one process, and prints
# the markdown table of docs/benchmarks.md ("From Python, beside Pinocchio's Python bindings").
#
#   scripts/pinocchio/bench_py.sh [bench_py.py options]     e.g. --rounds 9, --quick, --json FILE
#
# Uses the venv of setup.sh (made here if missing, PIN_VENV to move it), builds the denoc wheel
# in release with maturin into target/pinocchio/wheels, installs it into that venv (no
# dependencies: numpy is already there), then runs bench_py.py with that venv's Python.
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
. "$HERE/env.sh"
if ! "$PIN_PY" -c 'import pinocchio' 2>/dev/null; then
  "$HERE/setup.sh" >&2
fi
if [ ! -x "$PIN_VENV/bin/maturin" ]; then
  "$PIN_PY" -m pip install -q --disable-pip-version-check "maturin>=1.9,<2" >&2
fi
WHEELS="$(dirname "$PIN_VENV")/wheels"
rm -f "$WHEELS"/denoc-*.whl
"$PIN_VENV/bin/maturin" build --release -q -m "$ROOT/crates/denoc-py/Cargo.toml" -i "$PIN_PY" --out "$WHEELS" >&2
"$PIN_PY" -m pip install -q --disable-pip-version-check --force-reinstall --no-deps "$WHEELS"/denoc-*.whl >&2
echo "== load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) CPUs" >&2
# `import denoc` is the installed wheel: the script's folder holds no package of that name
exec "$PIN_PY" "$HERE/bench_py.py" "$@"
