#!/usr/bin/python3
"""The rotation speed-up of the HPT-with-current cases checked, from the outputs of
    emdem sweep cases/hpt/electric_speed.toml
Run
    /usr/bin/python3 tools/plot_electric_speed.py [--out OUT] [--docs DOCS]
Mixtures b1 and b4 turned at 25, 50 and 100 deg/s: the resistance against the sweep
(docs/hpt-electric/speed_check.png) and, between the <!-- generated:electric-speed --> markers of
docs/hpt-electric.md, each speed's resistance at the end of the turn beside the 25 deg/s run's,
its CoT and the largest inertial number of the turn. Members that have not finished are named as
such and left out of the figure."""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "python"))
import docs_blocks  # noqa: E402
import emdem  # noqa: E402
import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--out", default="out", help="folder holding electric_speed/ (the sweep's out)")
ap.add_argument("--docs", default="docs/hpt-electric", help="folder of the figures")
args = ap.parse_args()

SWEEP = os.path.join(args.out, "electric_speed")
MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "hpt-electric.md")
FAMILIES = [("b1", "5 % Product D"), ("b4", "30 % Product D")]
SPEEDS = [25, 50, 100]  # deg/s, slowest first: the reference
summary = os.path.join(SWEEP, "summary.csv")
if not os.path.exists(summary):
    sys.exit(f"{summary} not found: run emdem sweep cases/hpt/electric_speed.toml first")
rows = {r["member"]: r for r in emdem.read_summary(summary)}


def turn(m):
    """The turn's rows of member m (stage 2 on), or None where it has not finished."""
    if m not in rows or rows[m]["status"] != "finished":
        return None
    s = emdem.read_series(os.path.join(SWEEP, rows[m]["run"], "series.csv"))
    return s.where(s["stage"] >= 2)


fig, axes = plt.subplots(1, len(FAMILIES), figsize=(11, 4.2))
lines = ["| mixture | turn speed [deg/s] | status | final R [ohm] | against 25 deg/s | CoT (end) | largest inertial number |",
         "|---|---|---|---|---|---|---|"]
for ax, (fam, what) in zip(axes, FAMILIES):
    ref = turn(f"{fam}-{SPEEDS[0]}")
    for v in SPEEDS:
        m = f"{fam}-{v}"
        t = turn(m)
        if t is None:
            lines.append(f"| {fam} ({what}) | {v} | {rows[m]['status'] if m in rows else 'not run'} | | | | |")
            continue
        ok = t["open_circuit"] == 0
        ax.plot(t["sweep_m"][ok] * 1e3, t["resistance_ohm"][ok], lw=1.2, label=f"{v} deg/s")
        r = t["resistance_ohm"][-1]
        rel = f"{100 * (r / ref['resistance_ohm'][-1] - 1):+.1f} %" if ref is not None else "—"
        lines.append(f"| {fam} ({what}) | {v} | finished | {r:.3g} | {rel} | {t['cot'][-1]:.3f} | "
                     f"{np.nanmax(t['inertial_number']):.2g} |")
    ax.set_yscale("log")
    ax.set_xlabel("sweep at ERF_avg [mm]")
    ax.set_ylabel("resistance wheel-rail [ohm]")
    ax.set_title(f"{fam}: {what}, the turn at three speeds", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
fig.tight_layout()
os.makedirs(args.docs, exist_ok=True)
fig.savefig(os.path.join(args.docs, "speed_check.png"), dpi=110)
plt.close(fig)
docs_blocks.generated(MD, "electric-speed", "\n".join(lines))
