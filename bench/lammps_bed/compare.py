#!/usr/bin/python3
"""rig_steel_bed_3's R(F) driven by LAMMPS beside emdem's (bench/lammps_bed/run.sh).

    compare.py --load-checkpoint RIG     prints the checkpoint where RIG's load stage began and
                                         the piston's height there (m)
    compare.py --lammps-params           prints dt, the tsuji argument, the tangential damping ratio,
                                         the walls' modulus and the Mindlin stiffness that give LAMMPS
                                         emdem's contact law for the rig, then the steps and interval
    compare.py --perturb DATA EPS SEED OUT   DATA's positions each moved by up to EPS (m)
    compare.py --out DIR                 the comparison: the table, docs/lammps/bed3_rf.png and
                                         the generated block of docs/lammps.md
"""
import argparse
import glob
import math
import os
import random
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import docs_blocks  # noqa: E402
import emdem  # noqa: E402
import numpy as np  # noqa: E402

CASE = os.path.join(ROOT, "cases", "rig_steel_bed_3.toml")
ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--load-checkpoint")
ap.add_argument("--lammps-params", action="store_true")
ap.add_argument("--perturb", nargs=4, metavar=("DATA", "EPS", "SEED", "OUT"))
ap.add_argument("--out")
args = ap.parse_args()


def quantity(s):
    """A case-file quantity in SI (the few units this case uses)."""
    if not isinstance(s, str):
        return float(s)
    v, u = s.split()
    return float(v) * {"Pa": 1.0, "kg/m^3": 1.0, "mm": 1e-3, "m": 1.0}[u]


if args.load_checkpoint:
    rig = args.load_checkpoint
    s = emdem.read_series(os.path.join(rig, "series.csv"))
    load = s.where(s["stage"] >= 1)
    first = int(load["step"][0])
    steps = sorted(int(os.path.basename(p)[11:20]) for p in glob.glob(os.path.join(rig, "checkpoint_*.bin")))
    # the checkpoint written as the load stage began: between the settle's last row and the load's first
    last_settle = int(s.where(s["stage"] < 1)["step"][-1])
    at = [st for st in steps if last_settle <= st < first][-1:]
    if not at:
        sys.exit(f"{rig}: no checkpoint where the load stage begins")
    with open(CASE, "rb") as f:
        case = tomllib.load(f)
    k = [w["name"] for w in case["walls"]].index("piston")  # the checkpoint keeps the case's wall order
    ck = emdem.read_checkpoint(os.path.join(rig, f"checkpoint_{at[0]:09d}.bin"))
    zp = quantity(case["walls"][k]["point"][2]) + ck["walls"][k]["displacement_m"][2]
    print(os.path.join(rig, f"checkpoint_{at[0]:09d}.bin"), repr(float(zp)))
    sys.exit(0)

if args.lammps_params:
    # emdem's law (src/emdem/model/hertz_mindlin.hpp, core/materials.cpp) in pair granular's
    # terms: tsuji damping is alpha(e') sqrt(m* (4/3) E* a) against emdem's
    # 2 sqrt(5/6) |beta(e)| sqrt(2 E* a m*), so alpha(e') = 2 sqrt(5/6) |beta| sqrt(3/2); the
    # tangential damping is that times sqrt(S_t / S_n) = sqrt(4 G* / E*)
    with open(CASE, "rb") as f:
        case = tomllib.load(f)
    steel = next(m for m in case["materials"] if m["name"] == "steel")
    E, nu, rho = quantity(steel["youngs_modulus"]), steel["poisson_ratio"], quantity(steel["density"])
    e = next(i for i in case["interactions"] if i["materials"] == ["steel", "steel"])["restitution"]
    r = quantity(case["particles"][0]["diameter"]["value"]) / 2
    G = E / (2 * (1 + nu))
    dt = case["simulation"]["dt_fraction"] * math.pi * r * math.sqrt(rho / G) / (0.1631 * nu + 0.8766)
    beta = abs(math.log(e)) / math.sqrt(math.log(e) ** 2 + math.pi ** 2)
    alpha = 2 * math.sqrt(5 / 6) * beta * math.sqrt(1.5)
    poly = [1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218]  # LAMMPS' tsuji alpha(e')
    lo, hi = 0.01, 0.99
    for _ in range(200):  # alpha falls with e' on (0, 1): bisection
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if sum(c * mid ** k for k, c in enumerate(poly)) > alpha else (lo, mid)
    e_star, g_star = E / (2 * (1 - nu ** 2)), G / (2 * (2 - nu))
    # fix wall/gran's hertz/material takes E / (2 (1 - nu)) as the effective modulus (pair
    # granular E / (2 (1 - nu^2)), emdem's), so the walls get E / (1 + nu); the Mindlin
    # stiffness 8 G* is given outright (k_t = 8 G* a) for the pairs and the walls alike
    print(repr(dt), repr(0.5 * (lo + hi)), repr(math.sqrt(4 * g_star / e_star)), repr(E / (1 + nu)), repr(8 * g_star),
          round(0.06 / dt), round(0.5e-3 / dt))
    sys.exit(0)

if args.perturb:
    data, eps, seed, out = args.perturb
    rnd = random.Random(int(seed))
    lines, section = [], None
    for line in open(data).read().split("\n"):
        parts = line.split()
        if line.startswith(("Atoms", "Velocities")):
            section = line.split()[0]
        if section == "Atoms" and len(parts) == 7:
            parts[4:7] = [repr(float(v) + rnd.uniform(-float(eps), float(eps))) for v in parts[4:7]]
            line = " ".join(parts)
        lines.append(line)
    open(out, "w").write("\n".join(lines))
    sys.exit(0)

# --- the comparison -----------------------------------------------------------------------
out = args.out
runs = [  # label, series, load column, colour
    ("emdem", "emdem/series.csv", "piston_load_N", "k"),
    ("emdem, positions moved by 1e-12 m (seed 1)", "emdem_p1/series.csv", "piston_load_N", "0.55"),
    ("emdem, positions moved by 1e-12 m (seed 2)", "emdem_p2/series.csv", "piston_load_N", "0.75"),
    ("LAMMPS, 1 rank", "lammps1/electric.csv", "servo_load_N", "tab:red"),
    ("LAMMPS, 2 ranks", "lammps2/electric.csv", "servo_load_N", "tab:orange"),
    ("the rig itself (local damping 0.3, with its contact history)", None, "piston_load_N", "tab:blue"),
]


def curve(path, load_col):
    s = emdem.read_series(path)
    t = np.asarray(s["time_s"], float)
    return t, np.asarray(s[load_col], float), np.asarray(s["resistance_ohm"], float)


curves = {}
for label, path, col, _ in runs:
    if path is None:
        rig = emdem.read_series(os.path.join(out, "rig", "series.csv"))
        ld = rig.where(rig["stage"] >= 1)
        t = np.asarray(ld["time_s"], float)
        curves[label] = (t - t[0], np.asarray(ld[col], float), np.asarray(ld["resistance_ohm"], float))
    else:
        curves[label] = curve(os.path.join(out, path), col)

ref_t, ref_f, ref_r = curves["emdem"]
bands = [(1, 100), (100, 400), (400, 1000)]


def rel(label):
    """R of a run against emdem's at the same rows (the same time, so the same servo target)."""
    t, f, r = curves[label]
    n = min(len(t), len(ref_t))
    ok = np.isfinite(r[:n]) & np.isfinite(ref_r[:n]) & (ref_f[:n] >= 1)
    return ref_f[:n][ok], r[:n][ok] / ref_r[:n][ok] - 1, f[:n][ok] / ref_f[:n][ok] - 1


lines = ["| run | " + " | ".join(f"R, {a}-{b} N: max / mean abs. diff." for a, b in bands) + " | F at the end (N) | R at the end (ohm) |",
         "|---|" + "---|" * (len(bands) + 2)]
for label, _, _, _ in runs:
    t, f, r = curves[label]
    cells = []
    if label == "emdem" or label.startswith("the rig"):
        cells = ["reference" if label == "emdem" else ""] * len(bands)
        if label.startswith("the rig"):
            # the rig's rows are not the comparison's: interpolate R(F) on the loading curve
            fr, rr = f[np.isfinite(r)], r[np.isfinite(r)]
            keep = (ref_f >= 1) & np.isfinite(ref_r)
            d = np.interp(ref_f[keep], np.maximum.accumulate(fr), rr) / ref_r[keep] - 1
            cells = [f"{100 * np.max(np.abs(d[(ref_f[keep] >= a) & (ref_f[keep] < b)])):.1f} % / "
                     f"{100 * np.mean(np.abs(d[(ref_f[keep] >= a) & (ref_f[keep] < b)])):.1f} %" for a, b in bands]
    else:
        fr, d, _ = rel(label)
        cells = [f"{100 * np.max(np.abs(d[(fr >= a) & (fr < b)])):.1f} % / {100 * np.mean(np.abs(d[(fr >= a) & (fr < b)])):.1f} %"
                 for a, b in bands]
    lines.append(f"| {label} | " + " | ".join(cells) + f" | {f[-1]:.1f} | {r[-1]:.4g} |")

# the two codes as ensembles: the geometric means of emdem's three runs and LAMMPS' two, and
# emdem's run-to-run spread (the standard deviation of ln R over its three runs)
members = {"emdem": [r for r in runs if r[0].startswith("emdem")], "LAMMPS": [r for r in runs if r[0].startswith("LAMMPS")]}
n = min(len(curves[r[0]][0]) for r in members["emdem"] + members["LAMMPS"])
logs = {k: np.array([np.log(curves[r[0]][2][:n]) for r in v]) for k, v in members.items()}
spread = np.std(logs["emdem"], axis=0, ddof=1)
diff = np.exp(logs["LAMMPS"].mean(axis=0) - logs["emdem"].mean(axis=0)) - 1
f_ref = ref_f[:n]
ens = ["", f"| load band | LAMMPS' mean ({len(members['LAMMPS'])} runs) against emdem's ({len(members['emdem'])} runs): "
           "max / mean abs. diff. | emdem's run-to-run spread (s.d., mean over the band) | "
           "s.d. of that difference from the spread alone | rows |", "|---|---|---|---|---|"]
for a, b in [(1, 10), (10, 100)] + bands[1:]:
    m = (f_ref >= a) & (f_ref < b + (1 if b == bands[-1][1] else 0)) & np.isfinite(diff)
    sd = spread[m].mean()
    ens.append(f"| {a}-{b} N | {100 * np.max(np.abs(diff[m])):.1f} % / {100 * np.mean(np.abs(diff[m])):.1f} % | "
               f"{100 * sd:.2f} % | {100 * sd * math.sqrt(1 / len(members['emdem']) + 1 / len(members['LAMMPS'])):.2f} % | {m.sum()} |")
table = "\n".join(lines + ens)
print(table)

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 7.5), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
for label, _, _, colour in runs:
    t, f, r = curves[label]
    ok = np.isfinite(r) & (f > 0)
    a1.loglog(f[ok], r[ok], color=colour, lw=1.2 if label == "emdem" else 1.0, label=label)
    if label != "emdem" and not label.startswith("the rig"):
        fr, d, _ = rel(label)
        a2.semilogx(fr, 100 * d, color=colour)
for a, b in bands[1:]:
    a2.axvline(a, color="0.85", lw=0.8)
a2.axhspan(-1, 1, color="0.92")
a1.set_ylabel("bed resistance R (ohm)")
a1.legend(fontsize=7)
a1.set_title("rig_steel_bed_3's bed loaded from the same exported state (thesis Fig. 4.12's 3 layers)", fontsize=9)
a2.set_xlabel("piston load F (N)")
a2.set_ylabel("R against emdem's (%)")
a2.set_xlim(1, 1100)
fig.tight_layout()
png = docs_blocks.figure_path("bed3_rf.png", True, os.path.join(ROOT, "docs", "lammps"), None)
fig.savefig(png, dpi=110)
docs_blocks.generated(os.path.join(ROOT, "docs", "lammps.md"), "lammps-bed", table)
