#!/usr/bin/env bash
# Voro-Pack benchmark: a 1 mm sphere filled with fragments of a one-decade lognormal-like
# distribution whose sizes are scaled so the grain holds about N fragments (100 to 100,000);
# prints fragments, Lloyd steps, wall time, peak memory and R^2 / RMSE as a Markdown table.
# Usage: bench/pack.sh [threads] [N ...]   (default: 2 threads, 100 1000 10000 100000)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
threads=${1:-2}
shift || true
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(100 1000 10000 100000)
d=$(mktemp -d)
echo "| target fragments | fragments | generators | Lloyd steps | seconds ($threads threads) | peak RSS (MB) | R^2 | RMSE (%) |"
echo "|---|---|---|---|---|---|---|---|"
for n in "${counts[@]}"; do
  # cases/pack/lognormal_50_500um.csv gives about 600 fragments in a 1 mm sphere; the count
  # goes as size^-3
  f=$(awk -v n="$n" 'BEGIN{printf "%.6g", (600.0 / n) ^ (1.0 / 3.0)}')
  awk -F, -v f="$f" 'NR==1{print; next}{printf "%.6g,%s\n", $1 * f, $2}' cases/pack/lognormal_50_500um.csv > "$d/psd_$n.csv"
  /usr/bin/time -f "rss_kb=%M" -o "$d/time_$n.txt" build/emdem pack --shape sphere:1mm --psd "$d/psd_$n.csv" --seed 1 \
    --out "$d/c_$n.csv" --threads "$threads" > "$d/out_$n.txt"
  o="$d/out_$n.txt"
  frag=$(sed -n 's/^\([0-9]*\) fragments (\([0-9]*\) generators.*, \([0-9]*\) Lloyd steps.*/\1 \2 \3/p' "$o")
  secs=$(sed -n 's/.*, \([0-9.]*\) s$/\1/p' "$o")
  r2=$(sed -n 's/^R^2 = \([0-9.]*\).*RMSE = \([0-9.]*\) %.*/\1 \2/p' "$o")
  rss=$(sed -n 's/rss_kb=//p' "$d/time_$n.txt")
  read -r nf ng ns <<< "$frag"
  read -r rr rm <<< "$r2"
  echo "| $n | $nf | $ng | $ns | $secs | $((rss / 1024)) | $rr | $rm |"
done
rm -rf "$d"
