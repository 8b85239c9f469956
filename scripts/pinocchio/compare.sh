#!/usr/bin/env bash
# Times denoc and Pinocchio side by side on this machine and prints the ratio table of
# docs/benchmarks.md (markdown, on stdout).
#
#   scripts/pinocchio/compare.sh [ROUNDS]          (default 3 rounds)
#
# Needs scripts/pinocchio/setup.sh and scripts/pinocchio/build.sh run once. Each round times,
# robot after robot (crates/denoc/tests/data/pinocchio/robots.txt), first Pinocchio
# (target/pinocchio/bench) and then `denoc bench --json` on the same URDF, both pinned to one
# CPU with taskset when the machine has two or more. Both use 20 batches of ~10 ms (the
# defaults of both programs). report.py keeps, per robot and kernel, the lowest of the round
# medians of each side (other load on the machine only ever adds time). Raw JSON files are
# left in target/pinocchio/compare/.
set -euo pipefail
ROUNDS="${1:-3}"
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
. "$HERE/env.sh"
BENCH="$(dirname "$PIN_VENV")/bench"
[ -x "$BENCH" ] || { echo "no $BENCH: run scripts/pinocchio/setup.sh and build.sh first" >&2; exit 1; }
DATA="$ROOT/crates/denoc/tests/data/pinocchio"
OUT="$(dirname "$PIN_VENV")/compare"
PIN=""
command -v taskset >/dev/null && [ "$(nproc)" -ge 2 ] && PIN="taskset -c 1"
cargo build --release -q -p denoc-cli --manifest-path "$ROOT/Cargo.toml"
DENOC="$ROOT/target/release/denoc"
rm -rf "$OUT"
mkdir -p "$OUT"
ROBOTS=()
while read -r name urdf _; do
  case "$name" in ''|'#'*) continue ;; esac
  ROBOTS+=("$name")
  echo "$name $urdf" >> "$OUT/robots"
done < "$DATA/robots.txt"
for r in $(seq 1 "$ROUNDS"); do
  echo "== round $r/$ROUNDS (load average $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  while read -r name urdf; do
    $PIN "$BENCH" "$DATA/urdf/$urdf" > "$OUT/pinocchio_${name}_$r.json"
    $PIN "$DENOC" bench "$DATA/urdf/$urdf" --json > "$OUT/denoc_${name}_$r.json"
  done < "$OUT/robots"
done
"$PIN_PY" "$HERE/report.py" "$OUT" "$ROUNDS" "${ROBOTS[@]}"
