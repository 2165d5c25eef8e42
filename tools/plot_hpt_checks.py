#!/usr/bin/python3
"""The HPT-with-current procedure checked, from the outputs of
    emdem sweep cases/hpt/electric_speed.toml   (the turn at 25, 50 and 100 deg/s)
    emdem sweep cases/hpt/load_check.toml       (the base and the quick load procedure)
    emdem sweep cases/hpt/reduction_check.toml  (the reduction's parts and the gain, against the full size)
Run
    /usr/bin/python3 tools/plot_hpt_checks.py [--out OUT] [--docs DOCS]
Finished members are kept in results/ and read from there where out/ lacks them (emdem.kept).
For each check whose sweep has been run: the resistance of its mixtures under each variant
(docs/hpt-electric/speed_check.png, load_check.png, reduction_check.png, reduction_gain.png)
and, in the check's generated block of docs/hpt-electric.md (electric-speed, load-check,
reduction-check, reduction-gain), each variant's resistance at the end of the turn beside the
reference variant's (the first), its CoT, its largest inertial number and the steps it took;
where a check names full-size runs, each variant's final R against the full-size run's
(cases/hpt/full_size.toml). Members that have not finished are named as such and left out of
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
ap.add_argument("--results", default="results", help="where finished members are kept (emdem.kept)")
args = ap.parse_args()

MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "hpt-electric.md")
# Each check: its sweep's folder, docs block and figure, its mixtures, its variants (member
# suffix, label; the first is the reference), what the variants vary, the figure's x column,
# whether the figure shows the turn alone, and the groups of members (if any) whose spread in
# final R is the placement's own (one case from other seeds); full: for each mixture, the
# full-size member its variants are compared with.
CHECKS = [
    dict(folder="electric_speed", block="electric-speed", figure="speed_check.png",
         mixtures=[("b1", "5 % Product D"), ("b4", "30 % Product D")],
         variants=[("25", "25 deg/s"), ("50", "50 deg/s"), ("100", "100 deg/s")], ref="25 deg/s",
         what="turn speed", x="sweep_m", turn_only=True, seeds=[]),
    dict(folder="load_check", block="load-check", figure="load_check.png",
         mixtures=[("b1", "5 % Product D"), ("b4", "30 % Product D"), ("a5", "50 % Product B")],
         variants=[("base", "base: descent 0.05 m/s, gain 4e-5"), ("gain", "gain 1.6e-4"), ("descent", "descent 0.2 m/s"),
                   ("quick", "both: 0.2 m/s, gain 1.6e-4")], ref="base",
         what="load procedure", x="time_s", turn_only=False,
         seeds=[[f"{m}-seed{k}" for k in (3, 4, 5)] for m in ("b1", "b4", "b5", "a1")]),
    dict(folder="reduction_check", block="reduction-check", figure="reduction_check.png",
         mixtures=[("a1", "5 % Product B"), ("b4", "30 % Product D")],
         variants=[("reduced", "reduced: one fragment size"), ("gain", "servo gain 1.6e-4"),
                   ("engulfed", "overlaps to 2 r, engulfed removed"), ("numerics", "both: the full size's numerics"),
                   ("psd", "those + spread fragments (sizes x 1.5)")], ref="reduced",
         what="reduction", x="time_s", turn_only=False, seeds=[["a1-gain", "a1-gain-seed4", "a1-gain-seed5"]],
         full={"a1": "a1-full", "b4": "b4-full"}),
    dict(folder="reduction_check", block="reduction-gain", figure="reduction_gain.png",
         mixtures=[("a2", "10 % Product B"), ("a3", "20 % Product B"), ("a4", "30 % Product B")],
         variants=[("reduced", "reduced, base gain 4e-5"), ("gain", "reduced, servo gain 1.6e-4")], ref="reduced",
         what="servo gain", x="time_s", turn_only=False, seeds=[],
         full={"a2": "a2-full", "a3": "a3-full", "a4": "a4-full"}),
]
X_LABEL = {"sweep_m": "sweep at ERF_avg [mm]", "time_s": "time [ms]"}


def relative(r, ref, digits):
    """r against ref as a signed percentage, or as a factor where r is over ten times ref."""
    return f"{r / ref:.2g} times" if r > 10 * ref else f"{100 * (r / ref - 1):+.{digits}f} %"


def gap(folder):
    """The wheel-rail distance at the end of the run in folder, in mm."""
    return emdem.wall_gap(folder, "wheel", "rail")[-1] * 1e3


def check(folder, block, figure, mixtures, variants, ref, what, x, turn_only, seeds, full=None):
    rows = emdem.sweep_members(args.out, args.results, folder)  # finished members kept in results/
    if not rows:
        print(f"{os.path.join(args.out, folder, 'summary.csv')} not found: run emdem sweep cases/hpt/{folder}.toml "
              "for its figure and table")
        return

    def series(m):
        """Member m's rows, or None where it has not finished."""
        if m not in rows or rows[m]["status"] != "finished":
            return None
        return emdem.read_series(os.path.join(rows[m]["folder"], "series.csv"))

    fig, axes = plt.subplots(1, len(mixtures), figsize=(5.5 * len(mixtures), 4.2))
    lines = [f"| mixture | {what} | status | R where the turn starts [ohm] | final R [ohm] | against {ref} | CoT (end) | "
             "largest inertial number (turn) | steps (turn from) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for ax, (mix, label) in zip(axes, mixtures):
        first = series(f"{mix}-{variants[0][0]}")
        for suffix, text in variants:
            m = f"{mix}-{suffix}"
            if m not in rows:
                continue  # a variant this mixture is not run under
            s = series(m)
            if s is None:
                lines.append(f"| {mix} ({label}) | {text} | {rows[m]['status']} | | | | | | |")
                continue
            turn = s.where(s["stage"] >= 2)
            shown = turn if turn_only else s
            ok = shown["open_circuit"] == 0
            ax.plot(shown[x][ok] * 1e3, shown["resistance_ohm"][ok], lw=1.2, label=text)
            r = s["resistance_ohm"][-1]
            rel = relative(r, first["resistance_ohm"][-1], 1) if first is not None else "—"
            lines.append(f"| {mix} ({label}) | {text} | finished | {turn['resistance_ohm'][0]:.3g} | {r:.3g} | {rel} | "
                         f"{s['cot'][-1]:.3f} | {np.nanmax(turn['inertial_number']):.2g} | "
                         f"{int(s['step'][-1]):,} ({int(turn['step'][0]):,}) |")
        ax.set_yscale("log")
        ax.set_xlabel(X_LABEL[x])
        ax.set_ylabel("resistance wheel-rail [ohm]")
        ax.set_title(f"{mix}: {label}, by {what}", fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    placed = []
    for group in seeds:
        r = [rows[m]["resistance_ohm_final"] for m in group if rows.get(m, {}).get("status") == "finished"]
        if len(r) == len(group):
            placed.append(f"- The same case placed from other seeds ({', '.join(group)}): final R "
                          f"{', '.join(f'{v:.3g}' for v in r)} ohm, {100 * (min(r) / np.mean(r) - 1):+.1f} % to "
                          f"{100 * (max(r) / np.mean(r) - 1):+.1f} % about their mean.")
    if placed:
        lines += [""] + placed
    full_rows = emdem.sweep_members(args.out, args.results, "full_size") if full else {}
    against = []
    for mix, fm in (full or {}).items():
        if full_rows.get(fm, {}).get("status") != "finished":
            continue
        rf = full_rows[fm]["resistance_ohm_final"]
        done = [(text, rows[f"{mix}-{suffix}"]) for suffix, text in variants
                if rows.get(f"{mix}-{suffix}", {}).get("status") == "finished"]
        if done:
            against.append(f"- {mix} against {fm} ({rf:.3g} ohm, {int(full_rows[fm]['particles_final']):,} fragments at "
                           f"the end, gap {gap(full_rows[fm]['folder']):.3f} mm), each variant's "
                           "fragments at the end, gap and final R against it: " + "; ".join(
                               f"{text} ({int(r['particles_final']):,}, {gap(r['folder']):.3f} mm) "
                               f"{relative(r['resistance_ohm_final'], rf, 0)}" for text, r in done) + ".")
    if against:
        lines += [""] + against
    fig.tight_layout()
    os.makedirs(args.docs, exist_ok=True)
    fig.savefig(os.path.join(args.docs, figure), dpi=110)
    plt.close(fig)
    docs_blocks.generated(MD, block, "\n".join(lines))


for c in CHECKS:
    check(**c)
