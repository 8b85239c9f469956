#!/usr/bin/env bash
# Every test of the project, from a fresh clone: the Rust workspace (unit, integration,
# Pinocchio fixtures, CLI, doc-tests) and the Python package (pytest: the Pinocchio fixtures
# through Python, batches, errors, pickling, the sympy bridge, the notebook examples/fig3.ipynb).
#
# The Python side gets its own virtual environment (target/python-venv, made on the first
# run): maturin builds the release wheel of crates/denoc-py into target/wheels, pip installs
# it there with the test dependencies, and pytest runs against the installed wheel, as a user
# would. Needs: cargo, python3 (>= 3.9) with venv and pip, and the PyPI registry.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== Rust: cargo test --workspace"
cargo test --workspace

venv=target/python-venv
if [ ! -x "$venv/bin/python" ]; then
  echo "== Python: a virtual environment in $venv"
  python3 -m venv "$venv"
fi
echo "== Python: test dependencies"
"$venv/bin/python" -m pip install -q --disable-pip-version-check \
  "maturin>=1.9,<2" numpy pytest sympy nbclient nbformat ipykernel matplotlib mypy

echo "== Python: the wheel (maturin build --release)"
rm -f target/wheels/denoc-*.whl
"$venv/bin/maturin" build --release -q -m crates/denoc-py/Cargo.toml -i "$venv/bin/python" --out target/wheels
wheel=$(ls target/wheels/denoc-*.whl)
"$venv/bin/python" -m pip install -q --disable-pip-version-check --force-reinstall --no-deps "$wheel"
echo "wheel: $wheel ($(du -k "$wheel" | cut -f1) KiB)"

echo "== Python: pytest crates/denoc-py/tests"
# from the tests' folder, so that `import denoc` is the installed wheel, not the sources
# -rP: the measured figures the tests print (deviations from Pinocchio, the notebook's run time)
(cd crates/denoc-py/tests && "../../../$venv/bin/python" -m pytest -q -rP -p no:cacheprovider .)
