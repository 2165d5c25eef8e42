#!/usr/bin/env bash
# emdem-lammps beside emdem's own network solve on the settled beds of bench/network.sh (tiles
# of the bench bed between the floor and its top layer, z >= 41 mm): emdem's direct LDL^T and
# IC-CG (2 threads), emdem-lammps on 1 and 2 MPI ranks (hypre PCG + BoomerAMG), the time of each
# phase from its series (the slowest rank's), and the resistances side by side.
# Usage: bench/lammps_network.sh [sizes...]   (default: 20160 100800 302400)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
[ -x build/emdem-lammps ] || { echo "emdem-lammps is not built (scripts/bootstrap.sh installs liblammps-dev, libhypre-dev)"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(20160 100800 302400)
here=$(pwd)
echo "| spheres | branches | emdem direct (s) | emdem CG (s) | emdem-lammps ranks | contacts (s) | components (s) | assembly (s) | hypre setup+solve (s) | currents (s) | network, first / warm (s) | PCG iterations | R emdem (ohm) | R emdem-lammps (ohm) | rel. diff |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for n in "${sizes[@]}"; do
  got=$(/usr/bin/python3 bench/make_tiled_bed.py "$n" /tmp/emdem_network_bed.csv)
  d=$(mktemp -d)
  /usr/bin/python3 - "$d/bed.data" <<'PY'
import sys
rows = [l.split(",") for l in open("/tmp/emdem_network_bed.csv").read().split("\n")[1:] if l]
xs = [[float(v) for v in r[:4]] for r in rows]
hi = [max(p[k] + p[3] for p in xs) + 1e-3 for k in range(3)]
with open(sys.argv[1], "w") as f:
    f.write(f"bench bed tiles\n\n{len(xs)} atoms\n1 atom types\n\n-0.001 {hi[0]} xlo xhi\n-0.001 {hi[1]} ylo yhi\n-0.001 {max(hi[2], 0.1)} zlo zhi\n\nAtoms # sphere\n\n")
    for i, (x, y, z, r) in enumerate(xs):
        f.write(f"{i + 1} 1 {2 * r!r} 2500 {x!r} {y!r} {z!r}\n")
PY
  val() { sed -n "s/^$1 = //p" "$2"; }
  OMP_NUM_THREADS=2 build/emdem network bench/cases/network_bed.toml --solver direct > "$d/direct.txt"
  OMP_NUM_THREADS=2 build/emdem network bench/cases/network_bed.toml --solver cg > "$d/cg.txt"
  td=$(val first_solve_seconds "$d/direct.txt"); tc=$(val first_solve_seconds "$d/cg.txt"); re=$(val resistance_ohm "$d/direct.txt")
  nb=$(val branches "$d/direct.txt")
  for np in 1 2; do
    (cd "$d" && mpirun -np "$np" "$here/build/emdem-lammps" -var data bed.data "$here/bench/lammps_network/in.bed" \
       "$here/bench/lammps_network/network.toml" --log none > "lmp$np.log" 2>&1) || { tail "$d/lmp$np.log"; exit 1; }
    row=$(/usr/bin/python3 - "$d/electric.csv" "$re" <<'PY'
import csv, sys
r = list(csv.DictReader(open(sys.argv[1])))
a, b = r[0], r[-1]
R = float(a["resistance_ohm"]); Re = float(sys.argv[2])
print(f"{float(a['gather_seconds']):.3f} | {float(a['components_seconds']):.3f} | {float(a['assembly_seconds']):.3f} | "
      f"{float(a['hypre_seconds']):.3f} | {float(a['currents_seconds']):.3f} | {float(a['network_seconds']):.3f} / "
      f"{float(b['network_seconds']):.3f} | {a['iterations']} / {b['iterations']} | {Re:.12g} | {R:.12g} | {abs(R - Re) / Re:.1e}")
PY
)
    echo "| $got | $nb | $td | $tc | $np | $row |"
  done
  rm -rf "$d"
done
