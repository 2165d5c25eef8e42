#!/usr/bin/python3
"""emdem's drained shear of a sample beside LAMMPS' shear of the same sample (bench/triaxial/peer.sh).

    compare.py --shear-checkpoint RUN       prints the checkpoint where RUN's shear stage began
    compare.py --run RUN --lammps LOG ...   the comparison: q/p' and volumetric strain against
                                            axial strain, the table and peer_comparison.png
"""
import argparse
import glob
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
ap.add_argument("--lammps", action="append", default=[], help="LABEL=LOG of a LAMMPS run (repeatable)")
ap.add_argument("--strain", type=float, default=0.2)
ap.add_argument("--shear-stage", default="shear")
ap.add_argument("--same-footing", help="emdem's run of the exported sample set up as LAMMPS' (peer.sh)")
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

COLS = ("axial_strain", "q_over_p", "volumetric_strain", "coordination_number")


def lammps_curves(path):
    """The shear (the log's last run block) as axial strain, q/p', volumetric strain and CN, and
    the mean lateral stress."""
    blocks, cur, cols = [], None, None
    for line in open(path):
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
    p = (pxx + pyy + pzz) / 3
    curves = (1 - lz / lz[0], (pzz - 0.5 * (pxx + pyy)) / p, lx * ly * lz / (lx[0] * ly[0] * lz[0]) - 1, sh[:, col["c_ncs"]] / 3000.0)
    return curves, 0.5 * (pxx + pyy).mean()


def emdem_curves(rows):
    keep = rows["axial_strain"] <= args.strain + 1e-9
    return tuple(rows[c][keep] for c in COLS)


runs = []  # (label, curves, is LAMMPS)
if args.same_footing:
    runs.append(("emdem as LAMMPS (exported sample, no local damping)", emdem_curves(shear_rows(args.same_footing, 1)), False))
runs.append(("emdem, the case (local damping 0.2)", emdem_curves(shear_rows(args.run)), False))
lateral = {}
for spec in args.lammps:
    label, _, path = spec.rpartition("=")
    label = label or "LAMMPS"
    c, lateral[label] = lammps_curves(path)
    runs.append((label, c, True))
ref_label, ref = runs[0][0], runs[0][1]


def differences(c):
    """c against the reference run on c's rows from 1 % strain on (below it both rise steeply)."""
    ea, qp, ev, _ = c
    grid = (ea >= 0.01) & (ea <= args.strain)
    qi = np.interp(ea[grid], ref[0], ref[1])
    vi = np.interp(ea[grid], ref[0], ref[2])
    dq = qp[grid] - qi
    scale_v = max(np.abs(ref[2]).max(), np.abs(ev[grid]).max())
    return dq, np.abs(dq) / np.abs(qi), ev[grid] - vi, scale_v


def at(x, y, s):
    return float(np.interp(s, x, y))


short = [n if lmp else n.split(" (")[0] for n, _, lmp in runs]
lines = ["| axial strain | " + " | ".join(f"q/p' {n}" for n in short) + " | " + " | ".join(f"vol. strain {n}" for n in short) +
         " | CN " + " / ".join(short) + " |", "|" + "---|" * (2 * len(runs) + 2)]
for s in (0.005, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2):
    if s <= args.strain + 1e-9:
        lines.append(f"| {100 * s:g} % | " + " | ".join(f"{at(c[0], c[1], s):.3f}" for _, c, _ in runs) + " | "
                     + " | ".join(f"{at(c[0], c[2], s):+.4f}" for _, c, _ in runs) + " | "
                     + " / ".join(f"{at(c[0], c[3], s):.2f}" for _, c, _ in runs) + " |")
report = lines + [""]


def say(text):
    print(text)
    report.append(text)


print("\n".join(lines))
print()
for n, c, _ in runs[1:]:
    dq, rel_q, dv, scale_v = differences(c)
    say(f"- {n} against {ref_label}, from 1 % to {100 * args.strain:g} % axial strain: q/p' {dq.mean():+.3f} on average, "
        f"|difference| / reference {100 * rel_q.mean():.1f} % on average and {100 * rel_q.max():.1f} % at most; volumetric strain "
        f"{dv.mean():+.4f} on average, {np.abs(dv).max():.4f} at most ({100 * np.abs(dv).max() / scale_v:.0f} % of the largest |volumetric strain|).")
for n, v in lateral.items():
    say(f"- mean lateral stress in {n}'s shear: {v / 1e3:.2f} kPa (held at 100 kPa).")
for md, block in ((os.path.join(HERE, "..", "..", "docs", "triaxial.md"), "peer"),
                  (os.path.join(HERE, "..", "RESULTS.md"), "peer_triaxial")):
    if os.path.exists(md) and f"<!-- generated:{block} -->" in open(md).read():
        docs_blocks.generated(md, block, "\n".join(report))

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
styles = [("tab:blue", "-"), ("tab:green", "-"), ("tab:orange", "--"), ("tab:red", ":")]
for ax, (k, lab) in zip(axes, ((1, "q/p'"), (2, "volumetric strain (dilation > 0)"), (3, "coordination number"))):
    for (n, c, _), (colour, ls) in zip(runs, styles):
        ax.plot(100 * c[0], c[k], label=n, color=colour, ls=ls, lw=1.0)
    ax.set_xlabel("axial strain [%]")
    ax.set_ylabel(lab)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
fig.suptitle("The Iso sample (3,000 spheres) sheared from the same p'0 state by emdem and by LAMMPS", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(HERE, "peer_comparison.png"), dpi=110)
