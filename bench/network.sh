#!/usr/bin/env bash
# Network solve benchmark: settled beds of 10k to 1M spheres (tiled from the bench bed),
# assembled and solved by emdem (direct LDL^T and IC-preconditioned CG, 2 threads for the
# contact evaluation), the same exported matrix solved by SciPy's spsolve; prints a table.
# Usage: bench/network.sh [sizes...]   (default: 10000 20160 100800 302400 1008000)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh python3-scipy
scripts/build.sh >/dev/null
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(10000 20160 100800 302400 1008000)
echo "| spheres | branches | emdem direct (s) | emdem CG (s) | SciPy spsolve (s) | speed-up vs SciPy | R emdem (ohm) | R SciPy (ohm) | rel. diff |"
echo "|---|---|---|---|---|---|---|---|---|"
for n in "${sizes[@]}"; do
  got=$(/usr/bin/python3 bench/make_tiled_bed.py "$n" /tmp/emdem_network_bed.csv)
  d=$(mktemp -d)
  build/emdem network bench/cases/network_bed.toml --solver direct --repeat 3 --export "$d" > "$d/direct.txt"
  build/emdem network bench/cases/network_bed.toml --solver cg --repeat 3 > "$d/cg.txt"
  val() { sed -n "s/^$1 = //p" "$2"; }
  td=$(val solve_seconds "$d/direct.txt"); tc=$(val solve_seconds "$d/cg.txt")
  rd=$(val resistance_ohm "$d/direct.txt"); nb=$(val branches "$d/direct.txt")
  if [ "$got" -le 400000 ]; then
    /usr/bin/python3 bench/network_scipy.py "$d" > "$d/scipy.txt"
    ts=$(val scipy_seconds "$d/scipy.txt"); rs=$(val scipy_resistance_ohm "$d/scipy.txt")
    sp=$(awk -v a="$ts" -v b="$td" 'BEGIN{printf "%.1f", a/b}')
    rel=$(awk -v a="$rd" -v b="$rs" 'BEGIN{x=(a-b)/b; if (x<0) x=-x; printf "%.1e", x}')
  else
    ts="—"; rs="—"; sp="—"; rel="—"
  fi
  echo "| $got | $nb | $td | $tc | $ts | $sp | $rd | $rs | $rel |"
  rm -rf "$d"
done
