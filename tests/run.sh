#!/usr/bin/env bash
# Runs every test: packages the FMUs, runs the Rust tests (physics, C ABI through the
# packaged binaries, model description, certification bench) and the fmpy suite against
# target/fmu/*.fmu (including the `railfmu bench` command and its fmpy replay).
# Sets up everything it needs on a fresh machine (libclang, a Python venv in .venv
# with the pinned packages of tests/fmpy/requirements.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
. fmu/ensure-deps.sh
cargo run --release -p railfmu-pack -- --no-demo
cargo build --release -p fmu-broken-state   # the broken model of tests/broken_model.rs
cargo test --release --workspace
cargo build --release -p railfmu-bench   # the railfmu command, run by the fmpy suite
PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
    "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --disable-pip-version-check -r tests/fmpy/requirements.txt
.venv/bin/python -m pytest -q tests/fmpy
