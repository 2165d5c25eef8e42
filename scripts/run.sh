#!/usr/bin/env bash
# Builds emdem and runs a shipped case by name: scripts/run.sh settle_box
# (outputs in out/<name>/; any further arguments go to `emdem run`).
set -euo pipefail
cd "$(dirname "$0")/.."
name="${1:-settle_box}"
shift || true
[ -f "cases/$name.toml" ] || { echo "no case cases/$name.toml; shipped cases:"; ls cases/*.toml; exit 2; }
scripts/build.sh >/dev/null
exec build/emdem run "cases/$name.toml" "$@"
