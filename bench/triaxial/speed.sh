#!/usr/bin/env bash
# The triaxial timing (thesis ch. 5 at the issue's size): emdem's Iso sample at p'0 tiled
# N x N x N times (2: 24,000 spheres) and sheared for STEPS steps as the case shears it (local
# damping 0.2, lateral servo, network solved at every 0.2 ms row), by emdem on W threads and by
# LAMMPS on W ranks (bench/triaxial/in.triaxial: no local damping, no network). Prints
# particle-steps/s and what a 30,000-sphere shear to 45 % at 1 /s (1.5e6 steps) would take.
# Usage: bench/triaxial/speed.sh [RUN_DIR] [N] [STEPS] [W]   (defaults out/samples/Iso 2 5000 2)
set -euo pipefail
cd "$(dirname "$0")/../.."
run=${1:-out/samples/Iso}
n=${2:-2}
steps=${3:-5000}
workers=${4:-2}
scripts/bootstrap.sh lammps openmpi-bin >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT  # the tiled sample and both runs: tens of MB
ck=$(/usr/bin/python3 bench/triaxial/compare.py --shear-checkpoint "$run")
build/emdem export "$ck" --out "$tmp/p0.data" >/dev/null
/usr/bin/python3 bench/triaxial/tile.py "$tmp/p0.data" "$tmp/tiled.data" "$n"
atoms=$(awk '/ atoms$/ {print $1; exit}' "$tmp/tiled.data")
secs=$(awk -v s="$steps" 'BEGIN{printf "%.10g", s * 4e-7}')
bench/triaxial/fill_case.sh bench/triaxial/emdem_speed.toml.in "$tmp/tiled.data" "$secs" > "$tmp/speed.toml"
build/emdem run "$tmp/speed.toml" --threads "$workers" --quiet --out "$tmp/emdem" > "$tmp/emdem.log"
e_secs=$(sed -n 's/^done: [0-9]* steps in \([0-9.]*\) s.*/\1/p' "$tmp/emdem.log")
e_steps=$(sed -n 's/^done: \([0-9]*\) steps in.*/\1/p' "$tmp/emdem.log")
strain=$(awk -v s="$steps" 'BEGIN{printf "%.12g", 1 - exp(-0.5 * s * 4e-7)}')
(cd "$tmp" && mpirun --allow-run-as-root --oversubscribe -np "$workers" lmp -in "$OLDPWD/bench/triaxial/in.triaxial" \
  -var data tiled.data -var strain "$strain" -var hold 0 -log log.lammps > lmp.out 2>&1)
l_secs=$(sed -n 's/^Loop time of \([0-9.e+-]*\) on.*/\1/p' "$tmp/log.lammps" | tail -n1)
l_steps=$(awk '/^Step /{b=1; next} /^Loop time/{b=0} b && NF > 5 {last=$1} END{print last}' "$tmp/log.lammps")
awk -v n="$atoms" -v es="$e_steps" -v et="$e_secs" -v ls="$l_steps" -v lt="$l_secs" -v w="$workers" 'BEGIN{
  er = n * es / et; lr = n * ls / lt;
  printf "| code | workers | spheres | steps | seconds | particle-steps/s | 30,000 spheres to 45 %% at 1 /s (1.5e6 steps) |\n|---|---|---|---|---|---|---|\n";
  printf "| emdem (with the network at every 0.2 ms row) | %d threads | %d | %d | %.1f | %.3g | %.0f min |\n", w, n, es, et, er, 3e4 * 1.495e6 / er / 60;
  printf "| LAMMPS GRANULAR (no network) | %d ranks | %d | %d | %.1f | %.3g | %.0f min |\n", w, n, ls, lt, lr, 3e4 * 1.495e6 / lr / 60;
  printf "\nemdem / LAMMPS: %.2f\n", er / lr }'
