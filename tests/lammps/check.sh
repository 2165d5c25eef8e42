#!/usr/bin/env bash
# The emdem-lammps tests (ctest label mpi). Usage: check.sh EMDEM EMDEM_LAMMPS CASE [NP]
#   same NP      the bed solved by emdem-lammps on NP ranks has emdem's resistance to 1e-9, and
#                that of independent.py (SciPy, the formulas written again) to 1e-9
#   floating NP  a floating pair of spheres is dropped: same R and conducting particles as the bed
#   periodic NP  a periodic cell with the triaxial circuit (cell_face electrodes, no branch across
#                z) and without the insulation: emdem's resistance and branches to 1e-9 on NP ranks
#   open         an electrode no atom touches: an open circuit, R written as inf
#   run NP       a 200-step run solved every 100 steps: three rows, a dump per solve with the
#                atoms' potentials, the imposed 0.01 A through every solve
#   servo NP     a sphere between base and a servoed piston (in.servo): the piston closes in at
#                its approach speed, then holds the 100 N target, which the network's Hertz
#                load on both planes equals, and stands at 2 r - 2 delta(100 N) (closed form)
#   law          the contact law of bench/lammps_bed/in.bed3 (emdem's, in LAMMPS' terms) against
#                emdem's, one impact at a time: normal rebounds to 1e-8; rebounds that stick
#                (friction 10) to 1e-4 in velocity and spin; with emdem's hml (LAMMPS' friction
#                cap) sliding ones too, to 5e-4; plain lmp (skipped without it)
#   errors       a misspelt key, an atom type without material and a servo's bad force or
#                interval stop with the file and key named
#   keys         docs/lammps.md's key tables are the declared ones
set -euo pipefail
emdem=$1 driver=$2 what=$3 np=${4:-1}
src=$(cd "$(dirname "$0")" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$src"/in.bed "$src"/in.bed_floating "$src"/in.cell "$src"/in.servo "$src"/cell.data "$src"/*.toml "$work"/
sed -i "s#\.\./\.\./bench#$src/../../bench#" "$work"/in.bed "$work"/bed.toml
cd "$work"
lmp() { mpirun -np "$1" "$driver" "$2" "$3" > driver.log 2>&1 || { cat driver.log; exit 1; }; }
col() { /usr/bin/python3 -c "import csv,sys; r=list(csv.DictReader(open('electric.csv'))); print(r[int(sys.argv[2])][sys.argv[1]])" "$1" "${2:--1}"; }
close() { /usr/bin/python3 -c "import sys; a,b,t=map(float,sys.argv[1:]); d=abs(a-b)/abs(b); print(f'{a!r} vs {b!r}: {d:.2e}'); sys.exit(d > t)" "$1" "$2" "$3"; }
emdem_r=""
case $what in same|floating) emdem_r=$("$emdem" network bed.toml | sed -n 's/^resistance_ohm = //p') ;; esac
case $what in
  same)
    lmp "$np" in.bed bed_network.toml
    close "$(col resistance_ohm)" "$emdem_r" 1e-9
    close "$(col resistance_ohm)" "$(/usr/bin/python3 "$src"/independent.py "$src"/../../bench/data/bed_settled.data)" 1e-9
    [ "$(col conducting_particles)" = "$("$emdem" network bed.toml | sed -n 's/^conducting_particles = //p')" ]
    [ "$(col branches)" = "$("$emdem" network bed.toml | sed -n 's/^branches = //p')" ] ;;
  floating)
    lmp "$np" in.bed_floating bed_network.toml
    close "$(col resistance_ohm)" "$emdem_r" 1e-9
    n=$(col conducting_particles); [ "$n" = 20160 ] || { echo "conducting particles $n"; exit 1; } ;;
  periodic)
    for insulated in yes no; do
      if [ $insulated = no ]; then sed -i 's/^insulate_across/# insulate_across/' cell.toml cell_network.toml; fi
      lmp "$np" in.cell cell_network.toml
      close "$(col resistance_ohm)" "$("$emdem" network cell.toml | sed -n 's/^resistance_ohm = //p')" 1e-9
      [ "$(col branches)" = "$("$emdem" network cell.toml | sed -n 's/^branches = //p')" ]
    done ;;
  open)
    lmp 1 in.bed bed_open.toml
    [ "$(col open_circuit)" = 1 ] && [ "$(col resistance_ohm)" = inf ] && [ "$(col current_A)" = 0 ] ;;
  run)
    lmp "$np" in.bed bed_run.toml
    [ "$(/usr/bin/python3 -c "import csv; print(len(list(csv.DictReader(open('electric.csv')))))")" = 3 ]
    for k in 0 1 2; do close "$(col current_A $k)" 0.01 1e-12; [ "$(col open_circuit $k)" = 0 ]; done
    [ "$(col step)" = 200 ]
    for s in 0 100 200; do
      grep -q "ITEM: ATOMS id type x y z radius d_emdem_potential d_emdem_current" "electric_$s.dump"
    done
    # the source layer sits at the source's potential, R x I
    /usr/bin/python3 - <<'PY'
import csv
rows = list(csv.DictReader(open("electric.csv")))
v = float(rows[-1]["voltage_V"])
lines = open("electric_200.dump").read().split("ITEM: ATOMS")[1].split("\n")[1:]
top = [float(l.split()[6]) for l in lines if l.strip() and 0.0345 <= float(l.split()[4]) <= 0.05]
assert top and all(abs(p - v) <= 1e-12 * v for p in top), (v, top[:3])
PY
    ;;
  servo)
    lmp "$np" in.servo servo.toml
    close "$(col servo_displacement_m 1)" -1e-5 1e-9  # 1000 steps of 2e-7 s at 0.05 m/s, not yet touching
    for c in servo_load_N source_plane_force_N sink_plane_force_N; do close "$(col $c)" 100 1e-5; done
    /usr/bin/python3 - "$(col servo_displacement_m)" <<'PY'
import sys
E, nu, r, F, z0 = 2e11, 0.3, 1e-3, 100.0, 0.00201
delta = (3 * F / (4 * E / (2 * (1 - nu * nu)) * r ** 0.5)) ** (2 / 3)
got, want = float(sys.argv[1]), 2 * r - 2 * delta - z0
print(f"piston displacement {got!r} vs {want!r}: {abs(got - want) / delta:.2e} of delta")
sys.exit(abs(got - want) > 1e-4 * delta)
PY
    ;;
  law)
    command -v lmp > /dev/null || { echo "skipped: LAMMPS' lmp is not installed (scripts/bootstrap.sh installs it)"; exit 77; }
    bed="$src/../../bench/lammps_bed"
    read -r dt etsuji xgt ewall kt _ < <(/usr/bin/python3 "$bed/compare.py" --lammps-params)
    # emdem's hm where LAMMPS' law is the same (no slide); hml, with LAMMPS' cap, also sliding
    for g in wall pair; do
      for c in "0 0.3 hm" "0.002 10 hm" "0 0.3 hml" "0.002 0.3 hml" "0.2 0.3 hml"; do
        read -r vt mu model <<<"$c"
        sed -e "s/@VT@/$vt/" -e "s/@MU@/$mu/" -e "s/@MODEL@/$model/" "$bed/impact_$g.toml.in" > "$g.toml"
        "$emdem" run "$g.toml" --out "$g" --threads 1 --quiet > /dev/null
        lammps=$(cd "$bed" && command lmp -in "in.impact_$g" -var vt "$vt" -var mu "$mu" -var dt "$dt" -var etsuji "$etsuji" \
                   -var xgt "$xgt" -var ewall "$ewall" -var kt "$kt" -log none -echo none | sed -n 's/^REBOUND //p')
        PYTHONPATH="$src/../../python" /usr/bin/python3 - "$g" "$vt" "$model" $lammps <<'PY'
import glob, sys
import numpy as np
import emdem
run, vt, model, lam = sys.argv[1], float(sys.argv[2]), sys.argv[3], [float(v) for v in sys.argv[4:]]
P = emdem.read_checkpoint(sorted(glob.glob(f"{run}/checkpoint_*.bin"))[-1])["particles"]
i = int(np.argmin(P["id"]))
got = [P["v_m_per_s"][i][0], P["v_m_per_s"][i][2], P["w_rad_per_s"][i][1]]
print(run, vt, model, "emdem", got, "LAMMPS", lam)
# the normal rebound: exact but for rounding head on; an oblique contact turns its normal as
# the spheres pass, by the tangential law's small differences
assert abs(got[1] / lam[1] - 1) < (1e-8 if vt == 0 else 1e-6), "normal rebound"
# the tangential rebound: the contact arms differ by delta / r, about 1e-4 here
if vt > 0:
    tol = 1e-4 if model == "hm" else 5e-4
    assert abs(got[0] / lam[0] - 1) < tol and abs(got[2] / lam[2] - 1) < tol, "tangential rebound"
PY
      done
    done ;;
  errors)
    # refused RANKS INPUT FILE SED PATTERN WHAT: FILE edited by SED stops with PATTERN in the message
    refused() {
      sed "$4" "$3" > bad.toml
      if mpirun -np "$1" "$driver" "$2" bad.toml > e.log 2>&1; then echo "$6 ran"; exit 1; fi
      grep -q "$5" e.log || { cat e.log; exit 1; }
    }
    refused 1 in.bed bed_network.toml 's/^tolerance/tolerence/; s/^mode = "voltage"/mode = "voltage"\ntolerence = 1e-9/' \
      "bad.toml:[0-9]*: key 'network.tolerence'" "a misspelt key"
    refused 2 in.bed bed_network.toml 's/^types = \[1\]/types = [2]/' "atom type 1 has no material" "a type without material"
    refused 1 in.servo servo.toml 's/^force = "c_pzf"/force = "pzf"/' "bad.toml:[0-9]*: key 'servo.force'" \
      "a servo force that is no compute"
    refused 1 in.servo servo.toml 's/^force = "c_pzf"/force = "c_nothing"/' "LAMMPS has no compute 'nothing'" \
      "a servo on a missing compute"
    refused 1 in.servo servo.toml 's/^interval = 1$/interval = 3/' "bad.toml:[0-9]*: key 'servo.interval'.*not a multiple" \
      "a network interval off the servo's" ;;
  keys)
    "$driver" --keys --check "$src/../../docs/lammps.md" ;;
  *) echo "unknown check $what"; exit 2 ;;
esac
echo "ok: $what $np"
