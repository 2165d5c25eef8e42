#!/usr/bin/python3
"""Plots of the electro-mechanical validation rigs (thesis 4.4) from their outputs.

Run the rigs first (scripts/run.sh rig_single_particle, ... ; outputs in out/<case>/), then
    /usr/bin/python3 tools/plot_rigs.py [OUT_DIR] [DOCS_DIR] [--results DIR]
Writes docs/rigs/*.png and the numbers of docs/rigs.md (the tables between its
<!-- generated:NAME --> markers). A figure or table is redrawn only when every case it shows
has outputs, so a partial set of runs never replaces a complete one. A run that reached its end
is kept in results/<case>/ (emdem.case_run), and read from there where out/ lacks it. The closed
forms here are evaluated independently of emdem from the measured piston force (Hertz overlap
from F).
"""
import argparse
import csv
import functools
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python"))
import docs_blocks  # noqa: E402
import emdem  # noqa: E402
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("out", nargs="?", default="out", help="the runs' folder (out/<case>/)")
ap.add_argument("docs", nargs="?", default="docs/rigs", help="where the figures go (docs/rigs)")
ap.add_argument("--results", default="results", help="where finished runs are kept (emdem.kept)")
args = ap.parse_args()
OUT, DOCS = args.out, args.docs
MD = os.path.join(os.path.dirname(os.path.abspath(DOCS)), "rigs.md")
os.makedirs(DOCS, exist_ok=True)


def generated(name, text):
    docs_blocks.generated(MD, name, text)


@functools.cache
def run(case):
    """(folder, kept) of the case's finished run (emdem.case_run), kept once per case."""
    return emdem.case_run(OUT, args.results, case)


def rows(case):
    folder, _ = run(case)
    if folder is None:
        print(f"skip {case}: no finished run in {os.path.join(OUT, case)} or {os.path.join(args.results, case)}")
        return None
    with emdem.open_series(os.path.join(folder, "series.csv")) as f:
        return list(csv.DictReader(f))


def e_star(E1, n1, E2, n2):
    return 1 / ((1 - n1 ** 2) / E1 + (1 - n2 ** 2) / E2)


def overlap(F, es, rs):
    return (3 * F / (4 * es * math.sqrt(rs))) ** (2 / 3)


def r_pw(rho, rho_w, r, es, F):  # eq. 4.15
    d = overlap(F, es, r)
    return rho / (2 * math.pi * r) * math.log(2 * r / d - 1) + 0.5 * (rho + rho_w) * (es / (6 * F * r)) ** (1 / 3)


def r_pp(rho, r, es, F):  # eq. 4.11, equal spheres
    rs = r / 2
    L = 2 * r - overlap(F, es, rs)
    D = L / 2
    return 2 * rho / (2 * math.pi * r) * math.log((r + D) / (r - D)) + rho * (es / (6 * F * rs)) ** (1 / 3)


def quasi_static(row):
    top, bottom = float(row["top_fz_N"]), -float(row["bottom_fz_N"])
    return top > 0.1 and abs(top - bottom) < 2e-3 * top


def rig_curve(case, closed, title, label, fname):
    rs = rows(case)
    if rs is None:
        return None
    pts = [(float(r["top_fz_N"]), float(r["resistance_ohm"])) for r in rs if quasi_static(r)]
    F = [p[0] for p in pts]
    R = [p[1] for p in pts]
    err = max(abs(r / closed(f) - 1) for f, r in pts)
    fl = [F[0] * (F[-1] / F[0]) ** (k / 200) for k in range(201)]
    plt.figure(figsize=(6, 4.2))
    plt.plot(fl, [closed(f) * 1e3 for f in fl], "-", color="tab:blue", label=label)
    plt.plot(F[::4], [r * 1e3 for r in R[::4]], "o", ms=3.5, color="tab:red", label="emdem")
    plt.xlabel("normal force (N)")
    plt.ylabel("resistance (mOhm)")
    plt.title(title)
    plt.legend()
    plt.grid(alpha=0.3)
    plt.tight_layout()
    plt.savefig(os.path.join(DOCS, fname), dpi=120)
    plt.close()
    worst = max(pts, key=lambda p: abs(p[1] / closed(p[0]) - 1))
    hi = [abs(r / closed(f) - 1) for f, r in pts if f > 30]
    print(f"{case}: {len(pts)} quasi-static points, F {F[0]:.3g}..{F[-1]:.4g} N, "
          f"R {R[0]:.4g}..{R[-1]:.4g} ohm, max |R/closed - 1| = {err:.2e}")
    return (f"| `{case}` | {len(pts)} | {F[0]:.3g}–{F[-1]:.4g} N | {R[0] * 1e3:.4g} → {R[-1] * 1e3:.4g} mOhm | "
            f"{err * 100:.2g} % (at {worst[0]:.3g} N) | {max(hi) * 100:.2g} % |")


def main():
    es_nc = e_star(199.5e9, 0.312, 129.8e9, 0.343)
    table = []
    table.append(rig_curve("rig_single_particle", lambda F: 2 * r_pw(8e-8, 1.8e-8, 0.5e-3, es_nc, F),
              "Rig 1: nickel ball between copper pads (Fig. 4.5)", "eq. 4.21", "rig1_single_particle.png"))
    es_nn = e_star(199.5e9, 0.312, 199.5e9, 0.312)
    table.append(rig_curve("rig_particle_pair", lambda F: r_pp(8e-8, 0.5e-3, es_nn, F),
              "Rig 2: nickel-nickel contact (Fig. 4.6)", "eq. 4.11", "rig2_particle_pair.png"))
    es_ss = e_star(1.95e11, 0.27, 1.95e11, 0.27)
    chain = lambda F: 2 * r_pw(72e-8, 72e-8, 4e-3, es_ss, F) + 40 * r_pp(72e-8, 4e-3, es_ss, F)
    table.append(rig_curve("rig_bead_chain", chain, "Rig 3: chain of 41 stainless beads (Fig. 4.9)",
              "series sum 2 R_iw + 40 R_ij", "rig3_bead_chain_resistance.png"))
    if all(table):
        generated("chains", "| case | quasi-static points | load | R | largest deviation from the closed form | above 30 N |\n"
                            "|---|---|---|---|---|---|\n" + "\n".join(table))
    # potential along the chain at the snapshot nearest 100 N (thesis Fig. 4.8: 100 N, 1e-4 A)
    rs = rows("rig_bead_chain")
    folder, kept = run("rig_bead_chain")

    def potential():
        """The snapshot nearest 100 N: its load and each bead's (height, potential), low to high."""
        best = None
        for name in sorted(os.listdir(folder)):
            m = re.fullmatch(r"particles_(\d+)\.vtp", name)
            if not m:
                continue
            row = min(rs, key=lambda r: abs(int(r["step"]) - int(m.group(1))))
            F = float(row["top_fz_N"])
            if best is None or abs(F - 100) < abs(best[1] - 100):
                best = (os.path.join(folder, name), F)
        a = emdem.read_vtp(best[0])
        return {"load_N": best[1], "beads": sorted([float(p[2]), float(v)] for p, v in zip(a["points"], a["potential_V"]))}

    at = emdem.derived(folder, kept, "potential_near_100N", potential) if rs else None
    if at:
        load, zs = at["load_N"], at["beads"]
        plt.figure(figsize=(6, 4.2))
        plt.plot([z * 1e3 for z, _ in zs], [v * 1e3 for _, v in zs], "o-", ms=4, color="tab:red")
        plt.xlabel("bead centre height (mm)")
        plt.ylabel("potential (mV)")
        plt.title(f"Rig 3: potential along the chain at {load:.0f} N, 1e-4 A (Fig. 4.8)")
        plt.grid(alpha=0.3)
        plt.tight_layout()
        plt.savefig(os.path.join(DOCS, "rig3_bead_chain_potential.png"), dpi=120)
        plt.close()
        print(f"rig_bead_chain potential at {load:.1f} N: top bead {zs[-1][1]:.4g} V, bottom bead {zs[0][1]:.4g} V")
        generated("potential", f"At {load:.1f} N and 1e-4 A the potential falls from {zs[-1][1] * 1e6:.3g} micro-V "
                               f"(top bead) to {zs[0][1] * 1e6:.3g} micro-V (bottom bead).")
    # steel beds: R(F) in the loading phase and the high-load exponent
    beds = ((3, "tab:blue"), (5, "tab:green"), (10, "tab:red"))
    if not all(run(f"rig_steel_bed_{L}")[0] for L, _ in beds):
        print("skip rig 4: it needs the outputs of all three beds (rig_steel_bed_3, _5, _10)")
        return
    fig = plt.figure(figsize=(6, 4.2))
    bed_rows = []
    for L, colour in beds:
        rs = rows(f"rig_steel_bed_{L}")
        # quasi-static rows only: piston load plus the bed's weight balance what the base and the
        # cylinder wall (by friction) carry, within 5 % of the piston load
        weight = int(rs[-1]["particles"]) * 7850 * 4 / 3 * math.pi * 1e-9 * 9.81

        def balanced(r):
            fp, fb, fc = float(r["piston_fz_N"]), -float(r["base_fz_N"]), -float(r["cylinder_fz_N"])
            return abs(fp + weight - fb - fc) < 0.05 * fp

        pts = [(float(r["piston_fz_N"]), float(r["resistance_ohm"])) for r in rs
               if float(r["time_s"]) > 0.1 and float(r["piston_fz_N"]) > 5 and r["resistance_ohm"] not in ("inf", "nan")
               and balanced(r)]
        if len(pts) < 10:
            print(f"skip rig 4: rig_steel_bed_{L} has {len(pts)} quasi-static points")
            plt.close(fig)
            return
        hi = [(math.log(f), math.log(r)) for f, r in pts if f > 200]
        n = len(hi)
        mx = sum(x for x, _ in hi) / n
        my = sum(y for _, y in hi) / n
        slope = sum((x - mx) * (y - my) for x, y in hi) / sum((x - mx) ** 2 for x, _ in hi)
        plt.loglog([p[0] for p in pts], [p[1] * 1e3 for p in pts], ".", ms=3, color=colour,
                   label=f"{L} layers, n = {slope:.3f} (F > 200 N)")
        print(f"rig_steel_bed_{L}: weight {weight:.3f} N, {len(pts)} quasi-static points, R({pts[0][0]:.3g} N) = {pts[0][1]:.4g} ohm, "
              f"R({pts[-1][0]:.4g} N) = {pts[-1][1]:.4g} ohm, fitted n = {slope:.4f}")
        bed_rows.append(f"| {L} layers | {rs[-1]['particles']} | {pts[0][0]:.3g} N: {pts[0][1] * 1e6:.3g} micro-Ohm | "
                        f"{pts[-1][0]:.4g} N: {pts[-1][1] * 1e6:.3g} micro-Ohm | {slope:.3f} |")
    generated("beds", "| bed | spheres | lowest quasi-static load: R | highest load: R | fitted n of R ~ F^n, F > 200 N |\n"
                      "|---|---|---|---|---|\n" + "\n".join(bed_rows))
    plt.xlabel("piston force (N)")
    plt.ylabel("resistance (mOhm)")
    plt.title("Rig 4: steel particle beds, 0.01 A (Fig. 4.12)")
    plt.legend()
    plt.grid(alpha=0.3, which="both")
    plt.tight_layout()
    plt.savefig(os.path.join(DOCS, "rig4_steel_beds.png"), dpi=120)
    plt.close(fig)


main()
