#!/usr/bin/env bash
# The thesis' steel bed (rig_steel_bed_3, thesis 4.4.2.2) loaded by LAMMPS beside emdem
# (issue: LAMMPS under MPI). First single impacts, emdem's contact law against in.bed3's
# translation of it into LAMMPS' terms; then the rig's bed exported where its load stage
# begins, and its load stage run from that file and from MEMBERS - 1 copies with every
# position moved by up to 1e-12 m, each by emdem (its Hertz-Mindlin, hm, and hm with LAMMPS'
# friction cap, hml) and by LAMMPS through emdem-lammps (the same servo and network): how far
# apart the copies get sets what a comparison of two codes can show, so the codes are compared
# as ensembles. About 14 min on 2 cores.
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
# single contacts first: in.bed3's law against emdem's on one impact at a time (seconds)
imp="$out/impacts"
mkdir -p "$imp"
for g in wall pair; do
  for c in "0 0.3" "0.002 10" "0.002 0.3" "0.2 0.3"; do
    read -r vt mu <<<"$c"
    name="${g}_${vt}_${mu}"
    for model in hm hml; do
      sed -e "s/@VT@/$vt/" -e "s/@MU@/$mu/" -e "s/@MODEL@/$model/" "bench/lammps_bed/impact_$g.toml.in" > "$imp/${name}_$model.toml"
      build/emdem run "$imp/${name}_$model.toml" --out "$imp/${name}_$model" --threads 1 --quiet > /dev/null
    done
    (cd bench/lammps_bed && lmp -in "in.impact_$g" -var vt "$vt" -var mu "$mu" -var dt "$dt" -var etsuji "$etsuji" \
       -var xgt "$xgt" -var ewall "$ewall" -var kt "$kt" -log none -echo none) | sed -n 's/^REBOUND //p' > "$imp/$name.lammps"
  done
done
members=${MEMBERS:-6}  # the exported bed and MEMBERS - 1 copies with the positions moved by up to 1e-12 m
build/emdem export "$ck" --out "$out/bed_0.data"
for k in $(seq 1 $((members - 1))); do py --perturb "$out/bed_0.data" 1e-12 "$k" "$out/bed_$k.data"; done
run_name() { [ "$1" = hm ] && echo "emdem_$2" || echo "emdem_$1_$2"; }  # model member
for k in $(seq 0 $((members - 1))); do
  for model in hm hml; do
    sed -e "s|@DATA@|$here/$out/bed_$k.data|" -e "s|@ZP@|$zp|" -e "s|@MODEL@|$model|" bench/lammps_bed/emdem_load.toml.in \
      > "$out/$(run_name $model "$k").toml"
  done
done
sed -e "s|\${steps}|$steps|" -e "s|\${interval}|$interval|" -e "s|\${zp}|$zp|" bench/lammps_bed/network.toml.in > "$out/network.toml"
emdem_runs() {  # member: emdem's two models, one after the other
  for model in hm hml; do
    local r
    r=$(run_name $model "$1")
    build/emdem run "$out/$r.toml" --out "$out/$r" --threads 1 --quiet > "$out/$r.log"
  done
}
lammps() {  # member ranks
  local d="$out/lammps_$1_np$2"
  mkdir -p "$d"
  (cd "$d" && mpirun -np "$2" "$here/build/emdem-lammps" "$here/bench/lammps_bed/in.bed3" ../network.toml \
     -var data "../bed_$1.data" -var dt "$dt" -var zp "$zp" -var etsuji "$etsuji" -var xgt "$xgt" -var ewall "$ewall" \
     -var kt "$kt" --log none > run.log 2>&1) || { tail "$d/run.log"; return 1; }
}
# every member by emdem (both models) beside LAMMPS, two runs at a time; then the exported bed
# by LAMMPS on 2 ranks
for k in $(seq 0 $((members - 1))); do
  emdem_runs "$k" & a=$!
  lammps "$k" 1 & b=$!
  wait "$a"; wait "$b"
done
lammps 0 2
py --out "$out" | tee bench/lammps_bed/last_comparison.md
