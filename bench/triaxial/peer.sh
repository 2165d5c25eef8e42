#!/usr/bin/env bash
# The triaxial peer check of thesis ch. 5 (issue: drained triaxial): emdem's Iso sample at p'0
# sheared by LAMMPS (GRANULAR Hertz-Mindlin, fix deform, lateral stress by a barostat), beside
# emdem's own shear of the same sample. Needs a finished (or far enough) emdem run:
#   build/emdem sweep cases/triaxial/samples.toml     (or build/emdem run cases/triaxial_iso.toml)
# Usage: bench/triaxial/peer.sh [RUN_DIR] [STRAIN] [RANKS]   (defaults out/samples/Iso 0.2 1)
# Writes bench/triaxial/peer_comparison.png and prints the comparison (also in
# bench/triaxial/last_comparison.md and the generated blocks of docs/triaxial.md and
# bench/RESULTS.md). The times of these runs are not a benchmark: bench/triaxial/speed.sh is.
set -euo pipefail
cd "$(dirname "$0")/../.."
run=${1:-out/samples/Iso}
strain=${2:-0.2}
ranks=${3:-1}
scripts/bootstrap.sh lammps openmpi-bin >/dev/null
tmp=$(mktemp -d)
ck=$(/usr/bin/python3 bench/triaxial/compare.py --shear-checkpoint "$run")
build/emdem export "$ck" --out "$tmp/p0.data"
# LAMMPS twice, side by side: the deformation by remapping the positions (remap x) and by the
# atoms' own affine velocities (remap v; in.triaxial says what differs)
for remap in x v; do
  mkdir -p "$tmp/$remap"
  (cd "$tmp/$remap" && mpirun --allow-run-as-root --oversubscribe -np "$ranks" lmp -in "$OLDPWD/bench/triaxial/in.triaxial" \
    -var data ../p0.data -var strain "$strain" -var hold 2500 -var remap "$remap" -log log.lammps > lmp.out 2>&1) &
done
wait
cp "$tmp/x/log.lammps" bench/triaxial/last_log.lammps
cp "$tmp/v/log.lammps" bench/triaxial/last_log_remap_v.lammps
# emdem on the same footing as LAMMPS: the exported sample, no local damping, the same hold
bench/triaxial/fill_case.sh bench/triaxial/emdem_peer.toml.in "$tmp/p0.data" "$strain" > "$tmp/emdem_peer.toml"
build/emdem run "$tmp/emdem_peer.toml" --threads "$ranks" --quiet --out "$tmp/emdem_peer" > "$tmp/emdem_peer.log"
mkdir -p out
rm -rf out/triaxial_peer_emdem && cp -r "$tmp/emdem_peer" out/triaxial_peer_emdem
/usr/bin/python3 bench/triaxial/compare.py --run "$run" --strain "$strain" \
  --lammps "LAMMPS (remap x)=$tmp/x/log.lammps" --lammps "LAMMPS (remap v)=$tmp/v/log.lammps" \
  --same-footing out/triaxial_peer_emdem | tee bench/triaxial/last_comparison.md
