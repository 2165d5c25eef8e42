#!/usr/bin/python3
"""Platen force and bond breakage against platen displacement for the grain-crush cases.
Run scripts/run.sh grain_crush, grain_crush_weak and grain_crush_fsd first, then
    /usr/bin/python3 tools/plot_grain_crush.py [OUT_DIR] [DOCS_DIR] [--results DIR]
Writes docs/bonds/grain_crush.png and the table between docs/bonds.md's <!-- generated:crush -->
markers, once all three cases have finished runs (in out/, or kept in results/ by an earlier
call: emdem.case_run)."""
import argparse
import csv
import os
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
ap.add_argument("docs", nargs="?", default="docs/bonds", help="where the figure goes (docs/bonds)")
ap.add_argument("--results", default="results", help="where finished runs are kept (emdem.kept)")
args = ap.parse_args()
MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "bonds.md")
os.makedirs(args.docs, exist_ok=True)
CASES = ("grain_crush", "grain_crush_weak", "grain_crush_fsd")
RUNS = {c: emdem.case_run(args.out, args.results, c)[0] for c in CASES}
if not all(RUNS.values()):
    sys.exit("run " + ", ".join(CASES) + " first (scripts/run.sh NAME): the figure and table show all three")
table = ["| case | bonds | first bond breaks at | peak platen force | force at the end | broken at 0.4 mm | broken at the end | pieces at the end |",
         "|---|---|---|---|---|---|---|---|"]
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
for case, colour, label in (("grain_crush", "tab:blue", "thesis bonds (sigma_max 1e8 Pa)"),
                            ("grain_crush_weak", "tab:red", "weak bonds (sigma_max 2e5 Pa)"),
                            ("grain_crush_fsd", "tab:green", "weak bonds, Voro-Pack fragments 50-500 um")):
    with emdem.open_series(os.path.join(RUNS[case], "series.csv")) as f:
        rows = list(csv.DictReader(f))
    disp = [-float(r["top_dz_m"]) * 1e3 for r in rows]
    force = [float(r["top_fz_N"]) for r in rows]
    broken = [int(r["broken_bonds"]) for r in rows]
    total = int(rows[0]["bonds"]) + int(rows[0]["broken_bonds"])
    ax1.plot(disp, force, color=colour, label=label)
    ax2.plot(disp, [100.0 * b / total for b in broken], color=colour, label=label)
    peak = max(force)
    print(f"{case}: {total} bonds; peak platen force {peak:.4g} N at {disp[force.index(peak)]:.3f} mm; "
          f"broken at the end {broken[-1]} ({100.0 * broken[-1] / total:.1f} %); fragments at the end {rows[-1]['fragments']}")
    first = next((d for d, b in zip(disp, broken) if b > 0), None)
    at04 = min(range(len(disp)), key=lambda k: abs(disp[k] - 0.4))
    table.append(f"| `{case}` | {total} | {'—' if first is None else f'{first:.3f} mm'} | "
                 f"{peak:.3g} N at {disp[force.index(peak)]:.3f} mm | {force[-1]:.3g} N at {disp[-1]:.2f} mm | "
                 f"{100.0 * broken[at04] / total:.1f} % | {broken[-1]} ({100.0 * broken[-1] / total:.1f} %) | {rows[-1]['fragments']} |")
ax1.set_xlabel("platen displacement (mm)")
ax1.set_ylabel("platen force (N)")
ax1.set_yscale("symlog", linthresh=1e-3)
ax1.grid(alpha=0.3)
ax1.legend()
ax2.set_xlabel("platen displacement (mm)")
ax2.set_ylabel("broken bonds (%)")
ax2.grid(alpha=0.3)
fig.suptitle("1 mm silica grain (0.1 mm lattice or Voro-Pack fragments) crushed between steel platens at 0.05 m/s")
fig.tight_layout()
fig.savefig(os.path.join(args.docs, "grain_crush.png"), dpi=120)
docs_blocks.generated(MD, "crush", "\n".join(table))
