#!/usr/bin/env bash
# Builds emdem and runs the whole test suite (unit and end-to-end, via ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
