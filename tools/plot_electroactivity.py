#!/usr/bin/python3
"""Thesis Fig. 4.18 from the outputs of
    emdem sweep cases/hpt/electroactivity.toml
Run
    /usr/bin/python3 tools/plot_electroactivity.py [--out OUT] [--docs DOCS] [--partial-to-docs]
For Products B and D alone between wheel and rail (Voro-Pack fragments): (a) the electroactive
fragments and (b) the electroactivity index (eq. 4.22) of each BS 1377-2 sieve class, from each
run's last electroactivity_*.csv (the end of the turn), into docs/hpt-electric/fig_4_18.png and
the table between the <!-- generated:electroactivity --> markers of docs/hpt-electric.md. A
figure of runs that have not all finished goes to OUT/electroactivity/partial/ instead."""
import argparse
import glob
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
ap.add_argument("--out", default="out", help="folder holding electroactivity/ (the sweep's out)")
ap.add_argument("--docs", default="docs/hpt-electric", help="folder of the figures")
ap.add_argument("--partial-to-docs", action="store_true", help="write the figure of unfinished runs to the docs too")
args = ap.parse_args()

SWEEP = os.path.join(args.out, "electroactivity")
MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "hpt-electric.md")
MEMBERS = [("B-fsd", "Product B"), ("D-fsd", "Product D")]
summary_path = os.path.join(SWEEP, "summary.csv")
if not os.path.exists(summary_path):
    sys.exit(f"{summary_path} not found: run emdem sweep cases/hpt/electroactivity.toml first")
rows = {r["member"]: r for r in emdem.read_summary(summary_path)}


def classes(member):
    """The sieve classes of the run's last electroactivity CSV: (lower, upper, fragments, active), and its step."""
    files = sorted(glob.glob(os.path.join(SWEEP, rows[member]["run"], "electroactivity_*.csv")))
    if not files:
        return None, None
    data = np.genfromtxt(files[-1], delimiter=",", names=True)
    step = int(os.path.basename(files[-1]).split("_")[1].split(".")[0])
    return data, step


def label(lo, hi):
    """A class by its sieves in um, as BS 1377-2 names them (passing the smallest: '< 63')."""
    if lo == 0:
        return f"< {hi * 1e6:.0f}"
    return f"{lo * 1e6:.0f}-{hi * 1e6:.0f}" if np.isfinite(hi) else f"> {lo * 1e6:.0f}"


runs = {m: classes(m) for m, _ in MEMBERS if m in rows}
done = [m for m, _ in MEMBERS if m in rows and rows[m]["status"] == "finished"]
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
bins = sorted({(lo, hi) for m, (d, _) in runs.items() if d is not None for lo, hi in zip(d["lower_aperture_m"], d["upper_aperture_m"])})
x = np.arange(len(bins))
width = 0.38
for k, (m, name) in enumerate(MEMBERS):
    d, step = runs.get(m, (None, None))
    if d is None:
        continue
    by = {(lo, hi): (n, a) for lo, hi, n, a in zip(d["lower_aperture_m"], d["upper_aperture_m"], d["fragments"], d["electroactive"])}
    act = [by.get(b, (0, 0))[1] for b in bins]
    idx = [by[b][1] / by[b][0] if b in by and by[b][0] > 0 else 0 for b in bins]
    ax1.bar(x + (k - 0.5) * width, act, width, label=name)
    ax2.bar(x + (k - 0.5) * width, idx, width, label=name)
for ax in (ax1, ax2):
    ax.set_xticks(x)
    ax.set_xticklabels([label(lo, hi) for lo, hi in bins], fontsize=8)
    ax.set_xlabel("fragment diameter between BS 1377-2 sieves [um]")
    ax.legend(fontsize=8, ncol=2, loc="upper center")  # above the bars (the index axis ends at 1.2)
ax1.set_ylabel("electroactive fragments")
ax1.set_title("(a) electroactive fragments per sieve class (cf. thesis Fig. 4.18a)", fontsize=9)
ax2.set_ylabel("electroactivity index (eq. 4.22)")
ax1.set_ylim(0, 1.2 * ax1.get_ylim()[1])
ax2.set_ylim(0, 1.2)
ax2.set_title("(b) electroactivity index per sieve class (cf. thesis Fig. 4.18b)", fontsize=9)
fig.tight_layout()
complete = len(done) == len(MEMBERS)
fig.savefig(docs_blocks.figure_path("fig_4_18.png", complete, args.docs, os.path.join(SWEEP, "partial"), args.partial_to_docs),
            dpi=110)
plt.close(fig)

head = ["product", "status", "fragments", "snapshot step", "final R [ohm]"] + [label(lo, hi) + " um" for lo, hi in bins]
out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
for m, name in MEMBERS:
    if m not in rows:
        continue
    d, step = runs[m]
    r = rows[m]
    cells = [name, r["status"], f"{r['particles_final']:.0f}" if r["status"] == "finished" else "—", str(step),
             f"{r['resistance_ohm_final']:.3g}" if r["status"] == "finished" else "—"]
    by = {(lo, hi): (int(n), int(a)) for lo, hi, n, a in zip(d["lower_aperture_m"], d["upper_aperture_m"], d["fragments"], d["electroactive"])} if d is not None else {}
    cells += [f"{by[b][1]} / {by[b][0]} = {by[b][1] / by[b][0]:.3f}" if b in by else "—" for b in bins]
    out.append("| " + " | ".join(cells) + " |")
out.append("\nEach cell: electroactive fragments / fragments of the class = the index (eq. 4.22), in the run's last "
           "snapshot (the end of the turn).")
if complete:
    docs_blocks.generated(MD, "electroactivity", "\n".join(out))
else:
    print("\n".join(out))
