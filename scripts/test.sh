#!/usr/bin/env bash
# The whole test suite, the README's test command: the Rust workspace's tests, then the
# Python package's (built from source into a virtual environment, target/python-venv).
# The environment passes through (e.g. GRASPLAN_REQUIRE_BROWSER=1, CARGO_TARGET_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"

echo "== cargo test --workspace --locked"
cargo test --workspace --locked

echo "== python package (crates/grasplan-py)"
python="${PYTHON:-python3}"
if ! "$python" -c 'import sys; sys.exit(sys.version_info < (3, 9))' 2>/dev/null; then
  echo "error: the Python tests need Python 3.9 or newer as \`$python\` (set PYTHON=...)" >&2
  exit 1
fi
venv="$CARGO_TARGET_DIR/python-venv"
if ! "$venv/bin/python" -c 'import sys' 2>/dev/null; then
  echo "creating the virtual environment $venv"
  "$python" -m venv "$venv" || {
    echo "error: cannot create a virtual environment (on Debian: apt-get install python3-venv)" >&2
    exit 1
  }
fi
pip=("$venv/bin/python" -m pip --disable-pip-version-check)
start=$SECONDS
# The build backend in the environment itself (on its PATH), so that pip does not set up a
# fresh one per build; then the package from source with its test extra (pip builds and
# reinstalls it on every run). maturin builds in cargo's dev profile into the workspace's
# target directory: the first build compiles the library and its dependencies for the
# binding's own feature resolution (cargo builds one package there, without the other
# members and the dev-dependencies), later ones only what changed. A release build would
# take longer and share nothing with the tests' builds.
export PATH="$venv/bin:$PATH"
"${pip[@]}" install --quiet 'maturin>=1.9,<2'
MATURIN_PEP517_ARGS="--profile dev" "${pip[@]}" install --quiet --no-build-isolation \
  "./crates/grasplan-py[test]"
echo "python package built and installed in $((SECONDS - start)) s"

echo "== pytest crates/grasplan-py/tests"
"$venv/bin/python" -m pytest -p no:cacheprovider crates/grasplan-py/tests
