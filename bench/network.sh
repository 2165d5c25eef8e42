#!/usr/bin/env bash
# Network solve benchmark: settled beds of 10k to 1M spheres (tiled from the bench bed) between
# the floor and their top layer (z >= 41 mm), assembled and solved by emdem (direct LDL^T and
# IC-preconditioned CG, 2 threads for the contact evaluation); the same exported matrix solved
# by SciPy's spsolve (up to SCIPY_MAX spheres, default 110000: it takes ~30 s at 100k and grows
# faster than linearly); prints a Markdown table.
# Usage: bench/network.sh [sizes...]   (default: 10000 20160 100800 302400 1008000)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh python3-scipy
scripts/build.sh >/dev/null
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(10000 20160 100800 302400 1008000)
scipy_max=${SCIPY_MAX:-110000}
echo "| spheres | unknowns | branches | emdem direct, first (s) | emdem direct, repeat (s) | emdem CG, first (s) | SciPy spsolve (s) | speed-up first / repeat | R emdem (ohm) | R SciPy (ohm) | rel. diff |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for n in "${sizes[@]}"; do
  got=$(/usr/bin/python3 bench/make_tiled_bed.py "$n" /tmp/emdem_network_bed.csv)
  d=$(mktemp -d)
  build/emdem network bench/cases/network_bed.toml --solver direct --repeat 2 --export "$d" > "$d/direct.txt"
  # CG: the first solve only (a repeat would start from the converged potentials)
  build/emdem network bench/cases/network_bed.toml --solver cg > "$d/cg.txt"
  val() { sed -n "s/^$1 = //p" "$2"; }
  tf=$(val first_solve_seconds "$d/direct.txt"); td=$(val solve_seconds "$d/direct.txt"); tc=$(val first_solve_seconds "$d/cg.txt")
  rd=$(val resistance_ohm "$d/direct.txt"); nb=$(val branches "$d/direct.txt")
  nu=$(sed -n '3p' "$d/conductance.mtx" | cut -d' ' -f1)
  if [ "$got" -le "$scipy_max" ]; then
    /usr/bin/python3 bench/network_scipy.py "$d" > "$d/scipy.txt"
    ts=$(val scipy_seconds "$d/scipy.txt"); rs=$(val scipy_resistance_ohm "$d/scipy.txt")
    sp=$(awk -v a="$ts" -v b="$tf" -v c="$td" 'BEGIN{printf "%.1f / %.1f", a/b, a/c}')
    rel=$(awk -v a="$rd" -v b="$rs" 'BEGIN{x=(a-b)/b; if (x<0) x=-x; printf "%.1e", x}')
  else
    ts="—"; rs="—"; sp="—"; rel="—"
  fi
  echo "| $got | $nu | $nb | $tf | $td | $tc | $ts | $sp | $rd | $rs | $rel |"
  rm -rf "$d"
done
