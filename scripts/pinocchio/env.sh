# Sourced by the scripts beside it: where the venv is and where the wheel keeps its C++ files.
# Run directly as `env.sh prefix` it prints the wheel's install prefix.
: "${PIN_VENV:=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/target/pinocchio/venv}"
PIN_PY="$PIN_VENV/bin/python"
# cmeel packages install their C++ headers and libraries under <site-packages>/cmeel.prefix
pin_prefix() {
  "$PIN_PY" -c 'import os, sysconfig; print(os.path.join(sysconfig.get_paths()["purelib"], "cmeel.prefix"))'
}
export PIN_VENV PIN_PY
if [ "${BASH_SOURCE[0]}" = "$0" ] && [ "${1:-}" = prefix ]; then pin_prefix; fi
