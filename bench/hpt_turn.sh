#!/bin/bash
# The HPT turning stage's speed, binaries side by side: each binary restarts the same
# checkpoint of a turning run for SECONDS of wall time, in interleaved rounds, on THREADS
# threads; the rate is the run's last progress line (every 10 s, an average over about 30 s),
# so SECONDS should be a little over a multiple of 10.
# Usage: bench/hpt_turn.sh CHECKPOINT "THREADS..." ROUNDS SECONDS BINARY...
# e.g.   bench/hpt_turn.sh out/hpt_c2/checkpoint_000300000.bin "1 2" 3 21 /tmp/emdem_old build/emdem
set -euo pipefail
ck=$1 threads=$2 rounds=$3 secs=$4
shift 4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf "| round | threads | binary | steps/s |\n|---|---|---|---|\n"
for r in $(seq "$rounds"); do
  for t in $threads; do
    for b in "$@"; do
      rm -rf "$tmp/run"
      rate=$(timeout "$secs" "$b" run --restart "$ck" --out "$tmp/run" --threads "$t" --remove-lost 2>&1 |
        tr '\r' '\n' | grep -o '[0-9]* steps/s' | tail -1 | cut -d' ' -f1 || true)
      echo "| $r | $t | $b | $rate |"
    done
  done
done
