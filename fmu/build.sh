#!/usr/bin/env bash
# Builds every FMU (release), writes target/fmu/<ModelIdentifier>.fmu, prints what it
# built and runs the demo (a car collision through each packaged FMU).
set -euo pipefail
cd "$(dirname "$0")/.."
. fmu/ensure-deps.sh
cargo run --release -p railfmu-pack -- "$@"
