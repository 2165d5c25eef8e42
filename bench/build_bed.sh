#!/usr/bin/env bash
# Builds a settled static bed of N 2 mm spheres with emdem's own insertion and settling: the
# bench bed's physics (bench/cases/bed_static.toml: E 1e8 Pa, nu 0.3, 2500 kg/m^3, e 0.5,
# mu 0.5) in a square box whose side grows as sqrt(N / 20160) x 60 mm (the bench bed's
# 20,160 spheres on 60 x 60 mm), spheres inserted at random below 141 mm, poured under
# gravity and settled with local damping 0.3 at 0.2 of the Rayleigh step for 0.3 s.
# Writes OUT.csv (x,y,z,radius,material) from the final state.
# Usage: bench/build_bed.sh N OUT.csv [threads]
set -euo pipefail
cd "$(dirname "$0")/.."
n=$1
out=$2
threads=${3:-2}
scripts/build.sh >/dev/null 2>&1
side=$(awk -v n="$n" 'BEGIN{printf "%.6g", 60 * sqrt(n / 20160.0)}')
inner=$(awk -v s="$side" 'BEGIN{print s - 1}')
d=$(mktemp -d)
# the bench bed's material and interaction blocks, from its own case file (one source)
physics=$(sed -n '/^\[\[materials\]\]/,/^friction/p' bench/cases/bed_static.toml)
walls=""
for w in "x0|[0, 0, 0]|[1, 0, 0]" "x1|[\"$side mm\", 0, 0]|[-1, 0, 0]" "y0|[0, 0, 0]|[0, 1, 0]" \
         "y1|[0, \"$side mm\", 0]|[0, -1, 0]" "z0|[0, 0, 0]|[0, 0, 1]"; do
  IFS='|' read -r name point normal <<< "$w"
  walls+=$'[[walls]]\n'"name = \"$name\""$'\ntype = "plane"\nmaterial = "bead"\n'"point = $point"$'\n'"normal = $normal"$'\n\n'
done
cat > "$d/build_bed.toml" <<TOML
[simulation]
name = "build_bed_$n"
duration = "0.3 s"
dt_fraction = 0.2
gravity = [0, 0, "-9.81 m/s^2"]
skin = "0.2 mm"
local_damping = 0.3

[domain]
min = [0, 0, 0]
max = ["$side mm", "$side mm", "150 mm"]

$physics

[[particles]]
source = "insert"
count = $n
material = "bead"
region = { type = "box", min = ["1 mm", "1 mm", "1 mm"], max = ["$inner mm", "$inner mm", "141 mm"] }
max_attempts = 20000
diameter = { type = "fixed", value = "2 mm" }

$walls
[output]
vtk_interval = 0
checkpoint_interval = "1 s"
final_csv = true
TOML
build/emdem run "$d/build_bed.toml" --out "$d/out" --threads "$threads" --quiet | grep -E "^done|note" >&2
cp "$d/out/particles_final.csv" "$out"
tail -n1 "$d/out/series.csv" | awk -F, '{printf "final kinetic energy %s J\n", $3}' >&2
rm -rf "$d"
