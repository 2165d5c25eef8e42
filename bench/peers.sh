#!/usr/bin/env bash
# Side-by-side benchmark: emdem (1 and 2 threads) against LIGGGHTS and LAMMPS (1 and 2 MPI
# ranks) on the static-bed and pour problems of bench/README.md, in one go on this machine.
# Prints particle-steps per second, the ratios, and the physics check (contacts, kinetic
# energy) as a Markdown table; also writes it to bench/last_run.md.
# REPEAT=k (default 1): every code runs each configuration k times and its fastest run counts
# (the same for all codes; this VM's speed moves from minute to minute).
# BASELINE=path/to/another/emdem: that binary runs too, in the same run, and the table gets its
# rows and the ratio of this build to it (to check that a change keeps the speed).
# Usage: bench/peers.sh [static|pour|all]   (default all)
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-all}
repeat=${REPEAT:-1}
scripts/bootstrap.sh liggghts lammps openmpi-bin
scripts/build.sh >/dev/null
N=20160
tmp=$(mktemp -d)
mpi="mpirun --allow-run-as-root --oversubscribe -np"

emdem_run() {  # case threads [binary] -> "rate contacts ke"
  local bin=${3:-build/emdem}
  local out="$tmp/emdem_$1_$2_$(basename "$bin")"
  "$bin" run "bench/cases/$1.toml" --threads "$2" --quiet --out "$out" > "$out.log"
  local secs steps
  steps=$(sed -n 's/^done: \([0-9]*\) steps in \([0-9.]*\) s.*/\1/p' "$out.log")
  secs=$(sed -n 's/^done: \([0-9]*\) steps in \([0-9.]*\) s.*/\2/p' "$out.log")
  local last; last=$(tail -n1 "$out/series.csv")
  local ke contacts
  ke=$(echo "$last" | cut -d, -f4)        # translational, as the peers' thermo ke
  contacts=$(echo "$last" | cut -d, -f6)  # particle-particle contacts
  echo "$(awk -v n=$N -v s="$steps" -v t="$secs" 'BEGIN{printf "%.3g", n*s/t}') $contacts $ke"
}

peer_run() {  # code(liggghts|lmp) dir data nsteps ranks -> "rate contacts ke"
  local log="$tmp/$1_$(basename "$3")_$5.log"
  (cd "bench/peers/$2" && $mpi "$5" "$1" -in in.bed -var data "../../data/$3" -var nsteps "$4" -log none > "$log" 2>&1)
  local secs; secs=$(sed -n 's/^Loop time of \([0-9.e+-]*\) on.*/\1/p' "$log" | tail -n1)
  local last; last=$(awk -v n="$4" '$1 == n && NF == 4 {print}' "$log" | tail -n1)
  echo "$(awk -v n=$N -v s="$4" -v t="$secs" 'BEGIN{printf "%.3g", n*s/t}') $(echo "$last" | awk '{printf "%d %s", $4/2, $3}')"
}

report="bench/last_run.md"
{
  echo "### $(date -u +%Y-%m-%d) on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)), fastest of $repeat run(s) per code"
  echo
  echo "| problem | code | workers | particle-steps/s | emdem ratio | pp contacts at end | translational KE at end (J) |"
  echo "|---|---|---|---|---|---|---|"
} > "$report"

best_of() {  # command... -> its "rate contacts ke" line with the highest rate of REPEAT runs
  local best="" line
  for _ in $(seq "$repeat"); do
    line=$("$@")
    best=$(printf '%s\n%s\n' "$best" "$line" | awk 'NF == 3' | sort -g -k1,1 | tail -n1)
  done
  echo "$best"
}

bench_problem() {  # name case data steps
  local name=$1 kase=$2 data=$3 steps=$4
  for w in 1 2; do
    read -r er ec ek < <(best_of emdem_run "$kase" "$w")
    if [ -n "${BASELINE:-}" ]; then
      read -r br bc bk < <(best_of emdem_run "$kase" "$w" "$BASELINE")
      echo "| $name | emdem baseline ($BASELINE) | $w threads | $br | this build / baseline $(awk -v a="$er" -v b="$br" 'BEGIN{printf "%.3f", a/b}') | $bc | $bk |" >> "$report"
    fi
    read -r lr lc lk < <(best_of peer_run liggghts liggghts "$data" "$steps" "$w")
    read -r ar ac ak < <(best_of peer_run lmp lammps "$data" "$steps" "$w")
    {
      echo "| $name | emdem | $w threads | $er | — | $ec | $ek |"
      echo "| $name | LIGGGHTS 3.8 | $w ranks | $lr | $(awk -v a="$er" -v b="$lr" 'BEGIN{printf "%.2f", a/b}') | $lc | $lk |"
      echo "| $name | LAMMPS | $w ranks | $ar | $(awk -v a="$er" -v b="$ar" 'BEGIN{printf "%.2f", a/b}') | $ac | $ak |"
    } >> "$report"
  done
}

[ "$which" = all ] || [ "$which" = static ] && bench_problem "static bed" bed_static bed_settled.data 10000
[ "$which" = all ] || [ "$which" = pour ] && bench_problem "pour" pour pour_initial.data 40000
cat "$report"
rm -rf "$tmp"
