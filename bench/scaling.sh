#!/usr/bin/env bash
# Cost per particle-step against bed size: static settled beds of about 5k, 20k, 80k, 320k and
# 1M spheres, same physics as bench/cases/bed_static.toml, STEPS steps for the 1M bed and as
# many particle-steps for each of the others (default 200: about 10 s a run at 2 threads);
# also peak memory per particle of emdem and of LIGGGHTS (1 rank) on the 20k bed.
# BEDS=emdem (default): the 5k, 20k and 80k beds are built by emdem's own insertion and
# settling (bench/build_bed.sh, cached in $BED_CACHE, about 7 min the first time), 320k and 1M
# are 4 and 12 tiles of the 80k one unless $BED_CACHE already holds a bed of that size built
# directly (bench/build_bed.sh 322560 $BED_CACHE/bed_322560.csv: about 15 min on 2 cores;
# bench/build_bed.sh 1008000 $BED_CACHE/bed_1008000.csv: 51 min). Build them: tiled beds slump
# at their seams while timed (the 12-tile 1M bed lost 8 % of its contacts in 400 steps, see
# bench/RESULTS.md). BEDS=tiles: tiles of bench/data/bed_settled.data.
# THREADS=t (default 2): emdem's thread count.
# REPEAT=k (default 1): k rounds, each running every bed once; each bed's fastest run counts
# (rounds rather than k runs in a row, so that every bed sees the same minutes of this VM).
# Usage: bench/scaling.sh [STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-200}
repeat=${REPEAT:-1}
threads=${THREADS:-2}
scripts/bootstrap.sh liggghts openmpi-bin
scripts/build.sh >/dev/null
tmp=$(mktemp -d)
echo "| spheres | particle-steps/s ($threads threads) | ns per particle-step | contacts per particle at end | peak RSS (MB) | bytes per particle |"
echo "|---|---|---|---|---|---|"
beds=${BEDS:-emdem}
cache=${BED_CACHE:-/tmp/emdem_beds}
mkdir -p "$cache"
sizes="5000 20160 80640 322560 1008000"
largest=${sizes##* }
for n in $sizes; do
  if [ "$beds" = emdem ]; then
    base=$n
    [ "$n" -gt 80640 ] && [ ! -f "$cache/bed_$n.csv" ] && base=80640
    [ -f "$cache/bed_$base.csv" ] || bench/build_bed.sh "$base" "$cache/bed_$base.csv" 2 2>/dev/null
    if [ "$n" = "$base" ]; then
      cp "$cache/bed_$base.csv" "$tmp/bed_$n.csv"
      got=$(($(wc -l < "$tmp/bed_$n.csv") - 1))
    else
      side=$(awk -v n="$base" 'BEGIN{printf "%.9g", 0.06 * sqrt(n / 20160.0)}')
      got=$(/usr/bin/python3 bench/make_tiled_bed.py "$((n / 80640 * 80640))" "$tmp/bed_$n.csv" "$cache/bed_$base.csv" "$side")
    fi
  else
    got=$(/usr/bin/python3 bench/make_tiled_bed.py "$n" "$tmp/bed_$n.csv")
  fi
  echo "$got" > "$tmp/got_$n"
  # side walls where the bed settled: at its spheres' outer extent, max(x + r) and max(y + r).
  # (Walls 0.1 mm farther out, as this script had them until session 7, let the beds slump
  # while they were timed: in 500 steps the 5k bed lost a fifth of its contacts and the 80k
  # bed a twentieth, so the small beds ran with fewer contacts per particle and looked cheaper.)
  read -r xmax ymax < <(awk -F, 'NR>1 {if ($1+$4>x) x=$1+$4; if ($2+$4>y) y=$2+$4} END {printf "%.6f %.6f\n", x, y}' "$tmp/bed_$n.csv")
  # every bed runs as many particle-steps as the largest one in STEPS steps, so every run takes
  # about as long: this VM's speed swings by 10-30 % over minutes, and the fastest of k short
  # runs (a 20k bed's 500 steps take 0.3 s, the 1M bed's 20 s) caught its fast spells more often
  bed_steps=$(( steps * largest / n ))
  echo "$bed_steps" > "$tmp/steps_$n"
  sed -e "s/^steps = 10000/steps = $bed_steps/" \
      -e "s|max = \[\"60 mm\", \"60 mm\", \"100 mm\"\]|max = [$xmax, $ymax, 0.1]|" \
      -e "s|source = \"lammps\"|source = \"csv\"|" \
      -e "s|file = \"../data/bed_settled.data\"|file = \"$tmp/bed_$n.csv\"\nmaterial = \"bead\"|" \
      -e "/^materials = \[\"bead\"\]$/d" \
      -e "s|point = \[\"60 mm\", 0, 0\]|point = [$xmax, 0, 0]|" \
      -e "s|point = \[0, \"60 mm\", 0\]|point = [0, $ymax, 0]|" \
      bench/cases/bed_static.toml > "$tmp/bed_$n.toml"
done
# REPEAT rounds over all beds; each bed keeps its fastest run (this VM's speed moves by minutes)
for _ in $(seq "$repeat"); do
  for n in $sizes; do
    /usr/bin/time -f "%M" -o "$tmp/rss_$n" build/emdem run "$tmp/bed_$n.toml" --threads "$threads" --quiet --out "$tmp/out" > "$tmp/log"
    # the stepper's time alone: the final checkpoint (about 1 s at 1M) costs the same per sphere
    # on every bed, but the 1M bed spreads it over 200 steps and the 5k bed over 40,000
    t=$(sed -n 's/^stepping: \([0-9.]*\) s.*/\1/p' "$tmp/log")
    tail -n1 "$tmp/out/series.csv" | cut -d, -f6 > "$tmp/contacts_$n"  # particle-particle contacts at the end
    best=$(cat "$tmp/secs_$n" 2>/dev/null || true)
    awk -v a="$best" -v b="$t" 'BEGIN{print (a == "" || b < a) ? b : a}' > "$tmp/secs_$n"
    rm -rf "$tmp/out"
  done
done
for n in $sizes; do
  awk -v n="$(cat "$tmp/got_$n")" -v s="$(cat "$tmp/steps_$n")" -v t="$(cat "$tmp/secs_$n")" -v r="$(cat "$tmp/rss_$n")" \
    -v c="$(cat "$tmp/contacts_$n")" \
    'BEGIN{printf "| %d | %.3g | %.1f | %.2f | %.0f | %.0f |\n", n, n*s/t, t*1e9/(n*s), c/n, r/1024, r*1024/n}'
done
/usr/bin/time -f "%M" -o "$tmp/rss_l" bash -c "cd bench/peers/liggghts && liggghts -in in.bed -var data ../../data/bed_settled.data -var nsteps 100 -log none > /dev/null 2>&1"
echo
awk -v r="$(cat "$tmp/rss_l")" 'BEGIN{printf "LIGGGHTS 3.8, 1 rank, 20160-sphere bed: peak RSS %.0f MB, %.0f bytes per particle\n", r/1024, r*1024/20160}'
rm -rf "$tmp"
