#!/usr/bin/env bash
# Growth of the symbolic and the numeric analysis with the number of joints (issue 13):
# time and peak RSS (`/usr/bin/time -f "%e %M"`) of `denoc analyze MODEL --symbolic`
# (every inertial parameter a symbol) and `denoc analyze MODEL` (numeric, with the linear
# conditions) on seeded random revolute chains n = 2..10
# (`denoc::model::samples::random_chain(n, SEED, 0.0)` written as TOML by the example
# `random_chain_toml`) and on the bundled 6- and 7-joint arms.
#
# Usage: scripts/symbolic_growth.sh [SEED] [TIME_LIMIT_S] [MEMORY_LIMIT_MB] [MAX_N]
# Needs a release build: cargo build --release -p denoc-cli && cargo build --release -p denoc --example random_chain_toml
# Honours CARGO_TARGET_DIR. Prints a Markdown table.
set -u
seed=${1:-1}
limit=${2:-60}
mem_mb=${3:-2048}
max_n=${4:-10}
root=$(cd "$(dirname "$0")/.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
denoc=$target/release/denoc
chain=$target/release/examples/random_chain_toml
for b in "$denoc" "$chain"; do
    [ -x "$b" ] || { echo "missing $b: build it in release first" >&2; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# one run: prints "TIME s / PEAK MB" or what stopped it
run() {
    local out=$tmp/out err=$tmp/err tm=$tmp/time
    # the memory limit is a virtual-memory ulimit (a run past it fails to allocate)
    ( ulimit -v $((mem_mb * 1024)); timeout "$limit" /usr/bin/time -o "$tm" -f "%e %M" "$denoc" analyze "$@" >"$out" 2>"$err" )
    local rc=$?
    if [ $rc -eq 124 ]; then echo "> ${limit} s (timeout)"; return; fi
    if [ $rc -ne 0 ]; then
        if grep -q "bytes is more than the limit" "$err"; then
            echo "refused: $(grep -o '[0-9]* bytes is more' "$err" | awk '{printf "estimate %.0f MB", $1/1048576}')"
        elif grep -q "more than the limit" "$err"; then
            echo "refused: $(grep -o '[0-9]* [a-z ]* is more than the limit of [0-9]* [a-z ]*[a-z]' "$err" | head -1)"
        elif grep -q "memory allocation of" "$err"; then
            echo "> ${mem_mb} MB (allocation failed)"
        else
            echo "failed (rc $rc, $(tail -c 120 "$err" | tr '\n' ' '))"
        fi
        return
    fi
    awk '{printf "%.2f s / %.0f MB", $1, $2/1024}' "$tm"
}

echo "| model | n | symbolic (--max-memory 1T) | numeric + conditions | symbolic at the default limit |"
echo "|---|---:|---:|---:|---|"
for n in $(seq 2 "$max_n"); do
    f=$tmp/chain$n.toml
    "$chain" "$n" "$seed" > "$f"
    echo "| random chain (seed $seed) | $n | $(run "$f" --symbolic --max-memory 1T) | $(run "$f") | $(limit=5 run "$f" --symbolic | sed 's/^[0-9.]* s .*/runs/; s/^> 5 s.*/runs/') |"
done
for m in puma560:6 ur5:6 stanford:6 panda:7 iiwa:7; do
    dof=${m#*:}
    m=${m%:*}
    echo "| $m | $dof | $(run "$m" --symbolic --max-memory 1T) | $(run "$m") | $(limit=5 run "$m" --symbolic | sed 's/^[0-9.]* s .*/runs/; s/^> 5 s.*/runs/') |"
done
