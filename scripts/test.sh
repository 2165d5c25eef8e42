#!/usr/bin/env bash
# Builds emdem and runs the whole test suite (unit and end-to-end, via ctest), then the same
# suite built with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh), then
# a short fuzz run of the readers (scripts/fuzz.sh, 10 s per target).
# Arguments go to both ctest runs (e.g. -R NAME); with arguments the fuzz run is left out.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
# one OpenMP thread per test while ctest runs tests side by side (spinning threads would
# oversubscribe the cores); the thread-independence test sets its own thread counts
OMP_NUM_THREADS=1 ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
scripts/sanitize.sh "$@"
if [ $# -eq 0 ]; then scripts/fuzz.sh 10; fi
