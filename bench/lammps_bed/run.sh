#!/usr/bin/env bash
# The thesis' steel bed (rig_steel_bed_3, thesis 4.4.2.2) loaded by LAMMPS beside emdem
# (issue: LAMMPS under MPI): the rig's bed exported where its load stage begins, then the
# load stage run from that file by emdem and by LAMMPS through emdem-lammps (the same contact
# law, servo and network), and by emdem twice more from the file with every position moved by
# up to 1e-12 m: how far apart two runs of the same code get on this loading sets what a
# comparison of two codes can show. About 5 min on 2 cores.
# Usage: bench/lammps_bed/run.sh [OUT]   (default out/lammps_bed)
# Writes docs/lammps/bed3_rf.png, the lammps-bed block of docs/lammps.md and
# bench/lammps_bed/last_comparison.md.
set -euo pipefail
cd "$(dirname "$0")/../.."
scripts/build.sh >/dev/null
[ -x build/emdem-lammps ] || { echo "emdem-lammps is not built (scripts/bootstrap.sh installs liblammps-dev, libhypre-dev)"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
out=${1:-out/lammps_bed}
here=$(pwd)
mkdir -p "$out"
py() { /usr/bin/python3 bench/lammps_bed/compare.py "$@"; }
# the rig (its own curve is drawn beside), unless a finished run is there
grep -q '^done' "$out/rig.log" 2>/dev/null || build/emdem run cases/rig_steel_bed_3.toml --out "$out/rig" --threads 2 --quiet > "$out/rig.log"
read -r ck zp < <(py --load-checkpoint "$out/rig")
read -r dt etsuji xgt ewall kt steps interval < <(py --lammps-params)
build/emdem export "$ck" --out "$out/bed.data"
py --perturb "$out/bed.data" 1e-12 1 "$out/bed_p1.data"
py --perturb "$out/bed.data" 1e-12 2 "$out/bed_p2.data"
for v in "" _p1 _p2; do
  sed -e "s|@DATA@|$here/$out/bed$v.data|" -e "s|@ZP@|$zp|" bench/lammps_bed/emdem_load.toml.in > "$out/emdem$v.toml"
done
sed -e "s|\${steps}|$steps|" -e "s|\${interval}|$interval|" -e "s|\${zp}|$zp|" bench/lammps_bed/network.toml.in > "$out/network.toml"
lammps() {  # ranks
  mkdir -p "$out/lammps$1"
  (cd "$out/lammps$1" && mpirun -np "$1" "$here/build/emdem-lammps" "$here/bench/lammps_bed/in.bed3" ../network.toml \
     -var data ../bed.data -var dt "$dt" -var zp "$zp" -var etsuji "$etsuji" -var xgt "$xgt" -var ewall "$ewall" -var kt "$kt" --log none > run.log 2>&1) ||
    { tail "$out/lammps$1/run.log"; exit 1; }
}
emdem_run() { build/emdem run "$out/emdem$1.toml" --out "$out/emdem$1" --threads 1 --quiet > "$out/emdem$1.log"; }
emdem_run "" & emdem_run _p1 & wait
emdem_run _p2 & lammps 1 & wait
lammps 2
py --out "$out" | tee bench/lammps_bed/last_comparison.md
