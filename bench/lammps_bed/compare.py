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
import re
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
# The members: the exported bed (0) and copies with the positions moved by up to 1e-12 m, each
# loaded by emdem with its Hertz-Mindlin (emdem_K), by emdem with LAMMPS' friction cap
# (model hml, emdem_hml_K) and by LAMMPS on one rank (lammps_K_np1); the bed also on 2 ranks.
out = args.out
members = sorted(int(m.group(1)) for d in glob.glob(os.path.join(out, "emdem_*"))
                 if (m := re.fullmatch(r"emdem_(\d+)", os.path.basename(d))) and os.path.isdir(d))
members = [k for k in members if all(os.path.exists(os.path.join(out, d)) for d in
                                     (f"emdem_hml_{k}/series.csv", f"lammps_{k}_np1/electric.csv"))]
if not members:
    sys.exit(f"{out}: no member run by every setup (bench/lammps_bed/run.sh makes them)")


def curve(path, load_col):
    s = emdem.read_series(path)
    return np.asarray(s[load_col], float), np.asarray(s["resistance_ohm"], float)


runs = {"hm": {k: curve(os.path.join(out, f"emdem_{k}", "series.csv"), "piston_load_N") for k in members},
        "hml": {k: curve(os.path.join(out, f"emdem_hml_{k}", "series.csv"), "piston_load_N") for k in members},
        "lammps": {k: curve(os.path.join(out, f"lammps_{k}_np1", "electric.csv"), "servo_load_N") for k in members}}
two = os.path.join(out, "lammps_0_np2", "electric.csv")
lm2 = curve(two, "servo_load_N") if os.path.exists(two) else None
rig = emdem.read_series(os.path.join(out, "rig", "series.csv"))
rig = rig.where(rig["stage"] >= 1)
rig_f, rig_r = np.asarray(rig["piston_load_N"], float), np.asarray(rig["resistance_ohm"], float)

# rows at the same times (so the same servo target) in every run: R compared row by row
n = min(len(c[0]) for r in runs.values() for c in r.values())
if lm2:
    n = min(n, len(lm2[0]))
f_ref = runs["hm"][members[0]][0][:n]
logs = {s: np.array([np.log(runs[s][k][1][:n]) for k in members]) for s in runs}
means = {s: v.mean(axis=0) for s, v in logs.items()}
spreads = {s: v.std(axis=0, ddof=1) if len(members) > 1 else np.zeros(n) for s, v in logs.items()}
BANDS = [(1, 10), (10, 100), (100, 400), (400, 1000)]


def band(a, b):
    return (f_ref >= a) & (f_ref < (b + 1 if b == BANDS[-1][1] else b))


def stat(d, m):
    d = np.abs(d[m & np.isfinite(d)])
    if not len(d):
        return "—"
    return f"{100 * d.max():.1f} % / {100 * d.mean():.1f} %"


rule = "|---|" + "---|" * len(BANDS)
head = "| | " + " | ".join(f"{a}-{b} N" for a, b in BANDS) + " |"
rows = [head, rule]


def row(table, label, d):
    table.append(f"| {label} | " + " | ".join(stat(d, band(a, b)) for a, b in BANDS) + " |")


worst = lambda s: np.max(np.abs(np.exp(logs["lammps"] - logs[s]) - 1), axis=0)  # noqa: E731
row(rows, f"LAMMPS against emdem (hm) on the same file, the worst of the {len(members)} members", worst("hm"))
row(rows, f"LAMMPS against emdem (hml) on the same file, the worst of the {len(members)} members", worst("hml"))
row(rows, "emdem (hm), the members against member 0 (positions moved by up to 1e-12 m), the worst",
    np.max(np.abs(np.exp(logs["hm"][1:] - logs["hm"][0]) - 1), axis=0) if len(members) > 1 else np.full(n, np.nan))
if lm2:
    row(rows, "LAMMPS on 2 ranks against 1 rank, member 0", lm2[1][:n] / runs["lammps"][members[0]][1][:n] - 1)
keep = np.isfinite(rig_r)
row(rows, "the rig itself (local damping 0.3, its contact history) against emdem's (hm) mean",
    np.interp(f_ref, np.maximum.accumulate(rig_f[keep]), rig_r[keep]) / np.exp(means["hm"]) - 1)

ens = [head, rule]
m = len(members)
for a_, b_, label in (("lammps", "hm", "LAMMPS' mean against emdem's (hm)"), ("lammps", "hml", "LAMMPS' mean against emdem's (hml)"),
                      ("hml", "hm", "emdem's hml mean against its hm mean (the friction cap's own effect)")):
    row(ens, f"{label}, {m} members each: max / mean abs. diff.", np.exp(means[a_] - means[b_]) - 1)
for s, label in (("hm", "emdem (hm)"), ("hml", "emdem (hml)"), ("lammps", "LAMMPS")):
    ens.append(f"| {label}: run-to-run spread, s.d. (mean over the band) | "
               + " | ".join(f"{100 * spreads[s][band(a, b)].mean():.2f} %" for a, b in BANDS) + " |")
se = np.sqrt((spreads["hml"] ** 2 + spreads["lammps"] ** 2) / m)
ens.append("| s.d. of the difference of LAMMPS' and emdem's (hml) means from those spreads | "
           + " | ".join(f"{100 * se[band(a, b)].mean():.2f} %" for a, b in BANDS) + " |")
ens.append("| rows | " + " | ".join(str(int(band(a, b).sum())) for a, b in BANDS) + " |")

# single impacts: the rebound of the first sphere by LAMMPS and by emdem's two models, and the
# tangential impulse m (vt0 - vx) each gives (emdem's relative difference from LAMMPS')
def rebound(run):
    cks = sorted(glob.glob(os.path.join(run, "checkpoint_*.bin")))
    if not cks:
        sys.exit(f"{run}: the impact did not finish")
    P = emdem.read_checkpoint(cks[-1])["particles"]
    i = int(np.argmin(P["id"]))
    return P["v_m_per_s"][i][0], P["v_m_per_s"][i][2], P["w_rad_per_s"][i][1]


imp_lines = []
for path in sorted(glob.glob(os.path.join(out, "impacts", "*.lammps")), key=lambda p: ("pair" in p, p)):
    name = os.path.basename(path)[:-7]
    g, vt0, mu = name.split("_")
    lam = [float(v) for v in open(path).read().split()]
    if len(lam) != 3:
        sys.exit(f"{path}: LAMMPS' impact did not finish")
    hm, hml = (rebound(os.path.join(out, "impacts", f"{name}_{model}")) for model in ("hm", "hml"))
    jt = lambda r: float(vt0) - r[0]  # noqa: E731
    cells = [f"{(jt(r) / jt(lam) - 1):+.1e}" if jt(lam) != 0 else "none in either" for r in (hm, hml)]
    what = {"0": "normal", "0.002": "oblique, slow", "0.2": "oblique, fast"}[vt0]
    imp_lines.append(f"| {'sphere on the base' if g == 'wall' else 'two spheres'}, {what} (vt {vt0} m/s, mu {mu}) | "
                     f"{lam[1]:.9g} | {hm[1] / lam[1] - 1:+.1e} | {lam[0]:.6g} | {lam[2]:.6g} | {cells[0]} | {cells[1]} |")
impacts = ("| impact (normal speed 0.1 m/s) | LAMMPS' rebound vz (m/s) | emdem's (hm) vz against it | LAMMPS' vx (m/s) | LAMMPS' spin (rad/s) | "
           "tangential impulse, emdem hm against LAMMPS | hml against LAMMPS |\n|---|---|---|---|---|---|---|\n"
           + "\n".join(imp_lines)) if imp_lines else ""
table = ("One contact at a time (`impact_wall.toml.in`, `impact_pair.toml.in` against `in.impact_wall`, `in.impact_pair`):\n\n"
         + impacts + "\n\n" if impacts else "") + (
    "Run by run (max / mean abs. difference of R over the rows of each load band):\n\n" + "\n".join(rows)
    + "\n\nThe setups as ensembles (geometric means over the members):\n\n" + "\n".join(ens)
    + f"\n\nAt the end ({f_ref[-1]:.0f} N): R {math.exp(means['hm'][-1]):.4g} ohm (emdem, hm), "
    f"{math.exp(means['hml'][-1]):.4g} ohm (emdem, hml), {math.exp(means['lammps'][-1]):.4g} ohm (LAMMPS).")
print(table)

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 7.5), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
style = {"hm": ("0.3", "emdem (hm)"), "hml": ("tab:green", "emdem (hml: LAMMPS' friction cap)"), "lammps": ("tab:red", "LAMMPS, 1 rank")}
for s, (colour, label) in style.items():
    for i, k in enumerate(members):
        a1.loglog(runs[s][k][0], runs[s][k][1], color=colour, lw=0.7, alpha=0.7, label=f"{label}, each member" if i == 0 else None)
        if s != "hml":
            a2.semilogx(f_ref, 100 * (np.exp(logs[s][i] - means["hml"]) - 1), color=colour, lw=0.5, alpha=0.35)
if lm2:
    a1.loglog(lm2[0], lm2[1], color="tab:orange", lw=0.8, label="LAMMPS on 2 ranks, member 0")
a1.loglog(rig_f[keep], rig_r[keep], color="tab:blue", lw=1.0, label="the rig itself (local damping 0.3)")
a2.fill_between(f_ref, -200 * se, 200 * se, color="0.88", label="2 s.d. of the means' difference")
a2.semilogx(f_ref, 100 * (np.exp(means["lammps"] - means["hml"]) - 1), color="tab:red", lw=2, label="LAMMPS' mean")
a2.semilogx(f_ref, 100 * (np.exp(means["hm"] - means["hml"]) - 1), color="0.3", lw=2, label="emdem's hm mean")
a2.axhline(0, color="tab:green", lw=1)
a1.set_ylabel("bed resistance R (ohm)")
a1.legend(fontsize=7)
a1.set_title(f"rig_steel_bed_3's bed loaded from one exported state and {m - 1} copies moved by 1e-12 m", fontsize=9)
a2.set_xlabel("piston load F (N)")
a2.set_ylabel("R against emdem's hml mean (%)")
a2.legend(fontsize=7, ncol=2)
a2.set_xlim(1, 1100)
fig.tight_layout()
png = docs_blocks.figure_path("bed3_rf.png", True, os.path.join(ROOT, "docs", "lammps"), None)
fig.savefig(png, dpi=110)
docs_blocks.generated(os.path.join(ROOT, "docs", "lammps.md"), "lammps-bed", table)
