#!/usr/bin/python3
"""The HPT-with-current procedure checked, from the outputs of
    emdem sweep cases/hpt/electric_speed.toml   (the turn at 25, 50 and 100 deg/s)
    emdem sweep cases/hpt/load_check.toml       (the base and the quick load procedure)
Run
    /usr/bin/python3 tools/plot_hpt_checks.py [--out OUT] [--docs DOCS]
For each sweep that has been run: the resistance of its mixtures under each variant
(docs/hpt-electric/speed_check.png, load_check.png) and, between the <!-- generated:electric-speed -->
and <!-- generated:load-check --> markers of docs/hpt-electric.md, each variant's resistance at
the end of the turn beside the reference variant's (the first), its CoT, its largest inertial
number and the steps it took. Members that have not finished are named as such and left out of
the figure."""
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
ap.add_argument("--out", default="out", help="folder holding the sweeps' outputs (their out)")
ap.add_argument("--docs", default="docs/hpt-electric", help="folder of the figures")
args = ap.parse_args()

MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "hpt-electric.md")
# sweep folder, block, figure, mixtures, variants (member suffix, label; the first is the
# reference), the x column and whether the figure shows the turn alone
CHECKS = [
    ("electric_speed", "electric-speed", "speed_check.png", [("b1", "5 % Product D"), ("b4", "30 % Product D")],
     [("25", "25 deg/s"), ("50", "50 deg/s"), ("100", "100 deg/s")], "turn speed", "sweep_m", True),
    ("load_check", "load-check", "load_check.png",
     [("b1", "5 % Product D"), ("b4", "30 % Product D"), ("a5", "50 % Product B")],
     [("base", "base: descent 0.05 m/s, gain 4e-5"), ("gain", "gain 1.6e-4"), ("descent", "descent 0.2 m/s"),
      ("quick", "both: 0.2 m/s, gain 1.6e-4")], "load procedure", "time_s", False),
]
SEEDS = ("load_check", "b1-seed", [3, 4, 5])  # the placement's own spread: b1 under the base procedure
X_LABEL = {"sweep_m": "sweep at ERF_avg [mm]", "time_s": "time [ms]"}


def check(folder, block, figure, mixtures, variants, what, x, turn_only):
    sweep = os.path.join(args.out, folder)
    summary = os.path.join(sweep, "summary.csv")
    if not os.path.exists(summary):
        print(f"{summary} not found: run emdem sweep cases/hpt/{folder}.toml for its figure and table")
        return
    rows = {r["member"]: r for r in emdem.read_summary(summary)}

    def series(m):
        """Member m's rows (the turn's alone where turn_only), or None where it has not finished."""
        if m not in rows or rows[m]["status"] != "finished":
            return None
        s = emdem.read_series(os.path.join(sweep, rows[m]["run"], "series.csv"))
        return s.where(s["stage"] >= 2) if turn_only else s

    fig, axes = plt.subplots(1, len(mixtures), figsize=(5.5 * len(mixtures), 4.2))
    lines = [f"| mixture | {what} | status | final R [ohm] | against {variants[0][1].split(':')[0]} | CoT (end) | "
             "largest inertial number (turn) | steps (turn from) |",
             "|---|---|---|---|---|---|---|---|"]
    for ax, (mix, label) in zip(axes, mixtures):
        ref = series(f"{mix}-{variants[0][0]}")
        for suffix, text in variants:
            m = f"{mix}-{suffix}"
            if m not in rows:
                continue  # a variant this mixture is not run under
            s = series(m)
            if s is None:
                lines.append(f"| {mix} ({label}) | {text} | {rows[m]['status'] if m in rows else 'not run'} | | | | | |")
                continue
            ok = s["open_circuit"] == 0
            ax.plot(s[x][ok] * 1e3, s["resistance_ohm"][ok], lw=1.2, label=text)
            r = s["resistance_ohm"][-1]
            rel = f"{100 * (r / ref['resistance_ohm'][-1] - 1):+.1f} %" if ref is not None else "—"
            turn = s.where(s["stage"] >= 2)
            lines.append(f"| {mix} ({label}) | {text} | finished | {r:.3g} | {rel} | {s['cot'][-1]:.3f} | "
                         f"{np.nanmax(turn['inertial_number']):.2g} | {int(s['step'][-1]):,} ({int(turn['step'][0]):,}) |")
        ax.set_yscale("log")
        ax.set_xlabel(X_LABEL[x])
        ax.set_ylabel("resistance wheel-rail [ohm]")
        ax.set_title(f"{mix}: {label}, by {what}", fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    if folder == SEEDS[0]:
        r = [float(rows[f"{SEEDS[1]}{k}"]["resistance_ohm_final"]) for k in SEEDS[2]
             if rows.get(f"{SEEDS[1]}{k}", {}).get("status") == "finished"]
        if len(r) == len(SEEDS[2]):
            lines.append(f"\nb1 under the base procedure with its grains placed from seeds "
                         f"{', '.join(map(str, SEEDS[2]))}: final R {', '.join(f'{x:.3g}' for x in r)} ohm, "
                         f"{100 * (min(r) / np.mean(r) - 1):+.1f} % to {100 * (max(r) / np.mean(r) - 1):+.1f} % about their mean.")
    fig.tight_layout()
    os.makedirs(args.docs, exist_ok=True)
    fig.savefig(os.path.join(args.docs, figure), dpi=110)
    plt.close(fig)
    docs_blocks.generated(MD, block, "\n".join(lines))


for c in CHECKS:
    check(*c)
