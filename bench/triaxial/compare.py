#!/usr/bin/python3
"""emdem's drained shear of a sample beside LAMMPS' shear of the same sample (bench/triaxial/peer.sh).

    compare.py --shear-checkpoint RUN       prints the checkpoint where RUN's shear stage began
    compare.py --run RUN --lammps LOG ...   the comparison: q/p' and volumetric strain against
                                            axial strain, the table and peer_comparison.png
"""
import argparse
import glob
import math
import os
import re
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import docs_blocks  # noqa: E402
import emdem  # noqa: E402
import numpy as np  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--shear-checkpoint")
ap.add_argument("--run")
ap.add_argument("--lammps")
ap.add_argument("--strain", type=float, default=0.2)
ap.add_argument("--seconds", type=float, default=float("nan"))
ap.add_argument("--ranks", type=int, default=1)
ap.add_argument("--shear-stage", default="shear")
ap.add_argument("--same-footing", help="emdem's run of the exported sample set up as LAMMPS' (peer.sh)")
ap.add_argument("--emdem-seconds", type=float, default=float("nan"))
args = ap.parse_args()


def shear_index(run):
    """The index of the stage named --shear-stage in the run's case.toml (or the shipped case)."""
    case = os.path.join(run, "case.toml")
    with open(case if os.path.exists(case) else "cases/triaxial_iso.toml", "rb") as f:
        names = [st["name"] for st in tomllib.load(f)["stages"]]
    return names.index(args.shear_stage)


def shear_rows(run, index=None):
    s = emdem.read_series(os.path.join(run, "series.csv"))
    return s.where(s["stage"] >= (shear_index(run) if index is None else index))


if args.shear_checkpoint:
    run = args.shear_checkpoint
    first = int(shear_rows(run)["step"][0])
    steps = sorted(int(os.path.basename(p)[11:20]) for p in glob.glob(os.path.join(run, "checkpoint_*.bin")))
    before = [st for st in steps if st <= first]
    if not before:
        sys.exit(f"{run}: no checkpoint at or before the shear's first row (step {first})")
    print(os.path.join(run, f"checkpoint_{before[-1]:09d}.bin"))
    sys.exit(0)

# LAMMPS thermo: the last run block (the shear)
blocks, cur, cols = [], None, None
for line in open(args.lammps):
    if line.startswith("Step "):
        cols = line.split()
        cur = []
        blocks.append(cur)
    elif cur is not None and line.startswith("Loop time"):
        cur = None
    elif cur is not None:
        parts = line.split()
        if len(parts) == len(cols):
            try:
                cur.append([float(v) for v in parts])
            except ValueError:
                pass
sh = np.array(blocks[-1])
col = {c: k for k, c in enumerate(cols)}
lx, ly, lz = sh[:, col["Lx"]], sh[:, col["Ly"]], sh[:, col["Lz"]]
pxx, pyy, pzz = sh[:, col["c_pv[1]"]], sh[:, col["c_pv[2]"]], sh[:, col["c_pv[3]"]]
lmp_ea = 1 - lz / lz[0]
lmp_ev = lx * ly * lz / (lx[0] * ly[0] * lz[0]) - 1
lmp_p = (pxx + pyy + pzz) / 3
lmp_qp = (pzz - 0.5 * (pxx + pyy)) / lmp_p
lmp_cn = sh[:, col["c_ncs"]] / 3000.0

COLS = ("axial_strain", "q_over_p", "volumetric_strain", "coordination_number")


def curves(rows):
    keep = rows["axial_strain"] <= args.strain + 1e-9
    return tuple(rows[c][keep] for c in COLS)


em_ea, em_qp, em_ev, em_cn = curves(shear_rows(args.run))
runs = [("emdem, the case (local damping 0.2)", (em_ea, em_qp, em_ev, em_cn))]
if args.same_footing:
    runs.insert(0, ("emdem, as LAMMPS (exported sample, no local damping)", curves(shear_rows(args.same_footing, 1))))

# the differences on LAMMPS' rows from 1 % strain on (below it both rise steeply from 0)
grid = (lmp_ea >= 0.01) & (lmp_ea <= args.strain)


def differences(c):
    ea, qp, ev, _ = c
    qi = np.interp(lmp_ea[grid], ea, qp)
    vi = np.interp(lmp_ea[grid], ea, ev)
    dq = lmp_qp[grid] - qi
    scale_v = max(np.abs(ev).max(), np.abs(lmp_ev[grid]).max())
    return dq, np.abs(dq) / np.abs(qi), lmp_ev[grid] - vi, scale_v


def at(x, y, s):
    return float(np.interp(s, x, y))


head = "| axial strain | " + " | ".join(f"q/p' {n}" for n, _ in runs) + " | q/p' LAMMPS | " + \
       " | ".join(f"vol. strain {n.split(',')[1].split('(')[0].strip()}" for n, _ in runs) + " | vol. strain LAMMPS | CN (emdem's runs) | CN LAMMPS |"
lines = [head, "|" + "---|" * (2 * len(runs) + 5)]
for s in (0.005, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2):
    if s <= args.strain + 1e-9:
        lines.append(f"| {100 * s:g} % | " + " | ".join(f"{at(c[0], c[1], s):.3f}" for _, c in runs) + f" | {at(lmp_ea, lmp_qp, s):.3f} | "
                     + " | ".join(f"{at(c[0], c[2], s):+.4f}" for _, c in runs) + f" | {at(lmp_ea, lmp_ev, s):+.4f} | "
                     + " / ".join(f"{at(c[0], c[3], s):.2f}" for _, c in runs) + f" | {at(lmp_ea, lmp_cn, s):.2f} |")
report = lines + [""]


def say(text):
    print(text)
    report.append(text)


print("\n".join(lines))
print()
for n, c in runs:
    dq, rel_q, dv, scale_v = differences(c)
    say(f"- LAMMPS against {n}, from 1 % to {100 * args.strain:g} % axial strain: q/p' LAMMPS - emdem {dq.mean():+.3f} on average, "
        f"|difference| / emdem {100 * rel_q.mean():.1f} % on average and {100 * rel_q.max():.1f} % at most; volumetric strain "
        f"{dv.mean():+.4f} on average, {np.abs(dv).max():.4f} at most ({100 * np.abs(dv).max() / scale_v:.0f} % of the largest |volumetric strain|).")
say(f"- mean lateral stress in LAMMPS' shear: {0.5 * (pxx + pyy).mean() / 1e3:.2f} kPa (held at 100 kPa).")
if not math.isnan(args.seconds):
    say(f"- LAMMPS run: {args.seconds:.0f} s on {args.ranks} rank(s) for {int(sh[-1, 0])} steps of 3000 spheres "
        f"({3000 * sh[-1, 0] / args.seconds:.3g} particle-steps/s, including the hold).")
if args.same_footing and not math.isnan(args.emdem_seconds):
    steps = shear_rows(args.same_footing, 0)["step"][-1]
    say(f"- emdem's run of the same: {args.emdem_seconds:.0f} s on {args.ranks} thread(s) for {int(steps)} steps "
        f"({3000 * steps / args.emdem_seconds:.3g} particle-steps/s; both runs shared the machine with other runs, "
        f"so the times are not a benchmark).")

for md, block in ((os.path.join(HERE, "..", "..", "docs", "triaxial.md"), "peer"),
                  (os.path.join(HERE, "..", "RESULTS.md"), "peer_triaxial")):
    if os.path.exists(md) and f"<!-- generated:{block} -->" in open(md).read():
        docs_blocks.generated(md, block, "\n".join(report))

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
for ax, (k, ly_, lab) in zip(axes, ((1, lmp_qp, "q/p'"), (2, lmp_ev, "volumetric strain (dilation > 0)"),
                                     (3, lmp_cn, "coordination number"))):
    for (n, c), colour in zip(runs, ("tab:blue", "tab:green")):
        ax.plot(100 * c[0], c[k], label=n, color=colour, lw=1.0)
    ax.plot(100 * lmp_ea, ly_, label="LAMMPS GRANULAR (no local damping)", color="tab:orange", ls="--", lw=1.0)
    ax.set_xlabel("axial strain [%]")
    ax.set_ylabel(lab)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
fig.suptitle("The Iso sample (3,000 spheres) sheared from the same p'0 state by emdem and by LAMMPS", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(HERE, "peer_comparison.png"), dpi=110)
