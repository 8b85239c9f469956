#!/usr/bin/env bash
# Times denoc and Pinocchio side by side, in one run, on the same machine and the same URDFs.
#
#   scripts/bench_vs_pinocchio.sh [ROUNDS]        (default 3 rounds)
#
# Needs a Pinocchio timing harness built in $PIN_ANCHOR (default /tmp/pin-anchor) with its
# ./setup.sh and ./build.sh native16; that harness is not in this repository. Each round
# runs Pinocchio's bench_native16 and then `denoc bench --json` on every robot, both pinned to
# CPU 1; the report keeps, per robot and kernel, the lowest of the round medians (anything
# else running on the machine only ever adds time) and prints a markdown table of ratios.
set -euo pipefail
ROUNDS="${1:-3}"
PIN_ANCHOR="${PIN_ANCHOR:-/tmp/pin-anchor}"
HERE="$(cd "$(dirname "$0")/.." && pwd)"
OUT="${OUT:-$HERE/target/bench-vs-pinocchio}"
ROBOTS=(planar3 elbow3 ur5 ur10 kinova panda iiwa xarm7 z1 baxter_left chain12)
DATA="$HERE/crates/denoc/tests/data/pinocchio"
PIN="taskset -c 1"
command -v taskset >/dev/null || PIN=""
mkdir -p "$OUT"
cargo build --release -q -p denoc-cli --manifest-path "$HERE/Cargo.toml"
DENOC="$HERE/target/release/denoc"
only=$(IFS=,; echo "${ROBOTS[*]}")
for r in $(seq 1 "$ROUNDS"); do
  echo "== round $r/$ROUNDS (load: $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  (cd "$PIN_ANCHOR" && $PIN build/bench_native16 --only "$only" --json "$OUT/pinocchio_$r.json" >/dev/null)
  for robot in "${ROBOTS[@]}"; do
    urdf=$(awk -v n="$robot" '$1 == n { print $2 }' "$DATA/robots.txt")
    $PIN "$DENOC" bench "$DATA/urdf/$urdf" --json > "$OUT/denoc_${robot}_$r.json"
  done
done
python3 "$HERE/scripts/bench_report.py" "$OUT" "$ROUNDS" "${ROBOTS[@]}"
