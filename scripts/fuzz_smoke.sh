#!/usr/bin/env bash
# Smoke run of every fuzz target (fuzz/README.md): each for at most FUZZ_SECONDS (default 30)
# on the committed corpus, one at a time. Fails on any crash, hang (a unit over 5 s) or
# out-of-memory (over 2048 MB). New inputs go to a temporary folder, so the committed corpus is
# left as it is.
#
# Needs the nightly toolchain (`rustup toolchain list`); installs cargo-fuzz from crates.io
# when it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${FUZZ_SECONDS:-30}"
targets=(urdf toml toml_symbolic set vector simplify_target simplify_args simplify_rules)

if ! rustup toolchain list | grep -q '^nightly'; then
  echo "fuzz_smoke: the nightly toolchain is missing (cargo fuzz needs it): rustup toolchain install nightly" >&2
  exit 1
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  echo "== installing cargo-fuzz"
  cargo install cargo-fuzz --locked
fi

echo "== cargo fuzz build (no sanitizer, debug assertions on)"
cargo +nightly fuzz build -s none

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failed=()
for target in "${targets[@]}"; do
  mkdir -p "$work/$target/new" "$work/$target/artifacts"
  dict=()
  if [ -f "fuzz/dict/$target.dict" ]; then
    dict=("-dict=fuzz/dict/$target.dict")
  fi
  echo "== fuzz $target for ${seconds} s"
  # the first folder receives new inputs; the committed corpus is read only
  if cargo +nightly fuzz run -s none "$target" "$work/$target/new" "fuzz/corpus/$target" -- \
    -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 "${dict[@]}" \
    -artifact_prefix="$work/$target/artifacts/" >"$work/$target/log" 2>&1; then
    grep -E '^stat::number_of_executed_units|^Done [0-9]+ runs' "$work/$target/log" | tail -2 || true
  else
    echo "fuzz_smoke: $target failed; the end of its log:" >&2
    tail -40 "$work/$target/log" >&2
    for artifact in "$work/$target/artifacts/"*; do
      [ -e "$artifact" ] || continue
      echo "--- $(basename "$artifact") (base64):" >&2
      base64 "$artifact" | head -c 4000 >&2
      echo >&2
    done
    failed+=("$target")
  fi
done

if [ "${#failed[@]}" -ne 0 ]; then
  echo "fuzz_smoke: crashes, hangs or out-of-memory in: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz_smoke: ${#targets[@]} targets, ${seconds} s each, no crash"
