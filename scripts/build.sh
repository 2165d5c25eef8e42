#!/usr/bin/env bash
# Configures and builds emdem (Release) into build/. Installs missing Debian packages first.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
