#!/usr/bin/env bash
# Memory check of every model family under valgrind (not part of CI: about 10 min for
# 10^4 cycles per family): 0 errors and 0 bytes definitely lost, or exit code 1.
#   bash tests/memcheck.sh [cycles]     (default 10000; the FMUs must be packaged)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v valgrind >/dev/null || { echo "valgrind is missing: apt-get install valgrind" >&2; exit 1; }
cargo build --release --example memcheck
valgrind --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=1 \
    target/release/examples/memcheck "${1:-10000}"
