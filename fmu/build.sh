#!/usr/bin/env bash
# Builds every FMU (release), writes target/fmu/<ModelIdentifier>.fmu, prints what it
# built and runs the demo (a car collision through each packaged FMU); builds the
# railfmu command (target/release/railfmu, the certification bench).
set -euo pipefail
cd "$(dirname "$0")/.."
. fmu/ensure-deps.sh
cargo run --release -p railfmu-pack -- "$@"
cargo build --release -p railfmu-bench
echo "the certification bench: target/release/railfmu bench --help"
