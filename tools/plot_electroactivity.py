"""Thesis Figs. 4.18 and 4.16 from the outputs of
    emdem sweep cases/hpt/electroactivity.toml     (a tenth of Table 4.4's grains)
    emdem sweep cases/hpt/full_size.toml           (Table 4.4's grains, hours)
Run
    /usr/bin/python3 tools/plot_electroactivity.py [--out OUT] [--docs DOCS] [--partial-to-docs]
For Products B and D alone between wheel and rail (Voro-Pack fragments): (a) the electroactive
fragments and (b) the electroactivity index (eq. 4.22) of each BS 1377-2 sieve class, from each
run's last electroactivity_*.csv (the end of the turn), into docs/hpt-electric/fig_4_18.png (a
tenth) and fig_4_18_full.png (full size), and the tables between the
<!-- generated:electroactivity --> and <!-- generated:electroactivity-full --> markers of
docs/hpt-electric.md; for the full-size runs also R against time (fig_4_16_full.png) and their
run times, the mixtures (fig_4_33_full.png) and the Product D mixtures' heat map re-solved on their
final states (fig_4_35_full.png, with Product D alone as the 100 % column). A tenth's figure of runs that have not all finished goes to OUT/electroactivity/partial/
instead; the full-size figures show the members that finished and the table names the others.
Every finished member is kept in RESULTS/SWEEP/MEMBER (emdem.kept: its summary row, series and
log, and what this tool derives from its snapshots and checkpoints) and drawn from there where
out/ does not have it, so the full size, a sweep of many sessions, is drawn whole."""
import argparse
import glob
import os
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "python"))
import docs_blocks  # noqa: E402
import emdem  # noqa: E402
from emdem import fabric  # noqa: E402
import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import heatmap  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--out", default="out", help="folder holding electroactivity/ (the sweep's out)")
ap.add_argument("--docs", default="docs/hpt-electric", help="folder of the figures")
ap.add_argument("--results", default="results", help="where finished members are kept (emdem.kept)")
ap.add_argument("--partial-to-docs", action="store_true", help="write the figure of unfinished runs to the docs too")
args = ap.parse_args()

MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "hpt-electric.md")
# Table 4.4's fragment totals of the single products, beside the full-size runs'
THESIS_FRAGMENTS = {"Product B": 154497, "Product D": 82440}
MATERIAL = {"Product B": "productB", "Product D": "productD"}
TABLE_4_4_RHO = 4.31e-5  # ohm m, the products' measured resistivity (Table 4.4); the runs use 1e-6


def sweep_rows(folder, series=True):
    """The members of a sweep by name, from its summary.csv and the members kept in RESULTS
    (emdem.sweep_members; {} when neither has any); series=False keeps only the summary rows."""
    return emdem.sweep_members(args.out, args.results, folder, series)


def classes(row):
    """The sieve classes of the run's last electroactivity CSV: (lower, upper, fragments, active), and its step."""
    def compute():
        files = sorted(glob.glob(os.path.join(row["folder"], "electroactivity_*.csv")))
        if not files:
            return None
        data = np.genfromtxt(files[-1], delimiter=",", names=True)
        step = int(os.path.basename(files[-1]).split("_")[1].split(".")[0])
        return {"step": step, "classes": {n: np.atleast_1d(data[n]).tolist() for n in data.dtype.names}}
    got = emdem.derived(row["folder"], row["kept"], "electroactivity_classes", compute)
    if got is None:
        return None, None
    return {n: np.asarray(v) for n, v in got["classes"].items()}, got["step"]


def label(lo, hi):
    """A class by its sieves in um, as BS 1377-2 names them (passing the smallest: '< 63')."""
    if lo == 0:
        return f"< {hi * 1e6:.0f}"
    return f"{lo * 1e6:.0f}-{hi * 1e6:.0f}" if np.isfinite(hi) else f"> {lo * 1e6:.0f}"


def by_class(d):
    return {(lo, hi): (int(n), int(a)) for lo, hi, n, a in
            zip(d["lower_aperture_m"], d["upper_aperture_m"], d["fragments"], d["electroactive"])}


def figure_4_18(members, runs, path, title):
    """Fig. 4.18's two panels for the members that have a class table."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    bins = sorted({b for d, _ in runs.values() if d is not None for b in by_class(d)})
    x = np.arange(len(bins))
    width = 0.38
    for k, (m, name) in enumerate(members):
        d, _ = runs.get(m, (None, None))
        if d is None:
            continue
        by = by_class(d)
        ax1.bar(x + (k - 0.5) * width, [by.get(b, (0, 0))[1] for b in bins], width, label=name)
        ax2.bar(x + (k - 0.5) * width, [by[b][1] / by[b][0] if b in by and by[b][0] > 0 else 0 for b in bins],
                width, label=name)
    for ax in (ax1, ax2):
        ax.set_xticks(x)
        ax.set_xticklabels([label(lo, hi) for lo, hi in bins], fontsize=8)
        ax.set_xlabel("fragment diameter between BS 1377-2 sieves [um]")
        ax.legend(fontsize=8, ncol=2, loc="upper center")  # above the bars (the index axis ends at 1.2)
    ax1.set_ylabel("electroactive fragments")
    ax1.set_title(f"(a) electroactive fragments per sieve class{title} (cf. thesis Fig. 4.18a)", fontsize=9)
    ax2.set_ylabel("electroactivity index (eq. 4.22)")
    ax1.set_ylim(0, 1.2 * ax1.get_ylim()[1])
    ax2.set_ylim(0, 1.2)
    ax2.set_title(f"(b) electroactivity index per sieve class{title} (cf. thesis Fig. 4.18b)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return bins


def class_table(members, rows, runs, bins):
    head = ["product", "status", "fragments", "snapshot step", "final R [ohm]"] + [label(lo, hi) + " um" for lo, hi in bins]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m, name in members:
        if m not in rows:
            out.append(f"| {name} | not run |" + " |" * (len(head) - 2))
            continue
        d, step = runs.get(m, (None, None))
        r = rows[m]
        fin = r["status"] == "finished"
        cells = [name, r["status"], f"{r['particles_final']:.0f}" if fin else "—", str(step) if fin else "—",
                 f"{r['resistance_ohm_final']:.3g}" if fin else "—"]
        by = by_class(d) if d is not None and fin else {}
        cells += [f"{by[b][1]} / {by[b][0]} = {by[b][1] / by[b][0]:.3f}" if b in by else "—" for b in bins]
        out.append("| " + " | ".join(cells) + " |")
    out.append("\nEach cell: electroactive fragments / fragments of the class = the index (eq. 4.22), in the run's last "
               "snapshot (the end of the turn).")
    return out


def run_cells(folder):
    """A finished run's series and its table cells: fragments placed, steps, run time [min], threads,
    outputs' share [%], first closed path [ms], final R [ohm], CoT at the end."""
    s = emdem.read_series(os.path.join(folder, "series.csv"))
    r = np.where(s["open_circuit"] == 1, np.nan, s["resistance_ohm"])
    closed = s["time_s"][s["open_circuit"] == 0]
    total, outputs = emdem.read_run_log(folder)
    threads = emdem.read_run_threads(folder)
    resumed = emdem.run_log_resumed(folder)
    minutes = "—" if total is None else (f"resumed (last part {total / 60:.1f})" if resumed else f"{total / 60:.1f}")
    return s, [f"{s['particles'][0]:,.0f}", f"{int(s['step'][-1]):,}", minutes, str(threads) if threads else "—",
               f"{100 * outputs / total:.1f}" if total and outputs is not None else "—",
               f"{closed[0] * 1e3:.2f}" if len(closed) else "never",
               f"{r[-1]:.3g}" if np.isfinite(r[-1]) else "open", f"{s['cot'][-1]:.3f}"]


def plot_r(ax, s, text):
    """R against time (open circuits left out), a dotted line where the turn starts."""
    r = np.where(s["open_circuit"] == 1, np.nan, s["resistance_ohm"])
    line, = ax.plot(s["time_s"] * 1e3, r, lw=1.2, label=text)
    turn = s["time_s"][s["stage"] >= 2]
    if len(turn):
        ax.axvline(turn[0] * 1e3, color=line.get_color(), ls=":", lw=0.8)


def finish_r_axes(ax, title):
    ax.axhline(10, color="grey", lw=0.8, ls="--", label="10 ohm (a track circuit's limit)")
    ax.set_yscale("log")
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("wheel-rail resistance [ohm]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8)


# --- a tenth of the grains: cases/hpt/electroactivity.toml ---------------------------------------
TENTH = "electroactivity"
tenth_members = [("B-fsd", "Product B"), ("D-fsd", "Product D")]
tenth = sweep_rows(TENTH)
if not tenth:
    print(f"{os.path.join(args.out, TENTH, 'summary.csv')} not found: run emdem sweep cases/hpt/electroactivity.toml "
          "for the tenth's figure and table")
else:
    runs = {m: classes(tenth[m]) for m, _ in tenth_members if m in tenth}
    complete = all(m in tenth and tenth[m]["status"] == "finished" for m, _ in tenth_members)
    bins = figure_4_18(tenth_members, runs,
                       docs_blocks.figure_path("fig_4_18.png", complete, args.docs, os.path.join(args.out, TENTH, "partial"),
                                               args.partial_to_docs), ", a tenth of the grains")
    table = class_table(tenth_members, tenth, runs, bins)
    if complete:
        docs_blocks.generated(MD, "electroactivity", "\n".join(table))
    else:
        print("\n".join(table))

# --- Table 4.4's grains: cases/hpt/full_size.toml ------------------------------------------------
FULL = "full_size"
full_members = [("B-full", "Product B"), ("D-full", "Product D")]
full = sweep_rows(FULL)
done = [(m, n) for m, n in full_members if m in full and full[m]["status"] == "finished"]
if not full:
    print(f"{os.path.join(args.out, FULL, 'summary.csv')} not found: run emdem sweep cases/hpt/full_size.toml "
          "for the full-size figures and table")
elif not done:
    print("cases/hpt/full_size.toml: no member has finished yet")
else:
    runs = {m: classes(full[m]) for m, _ in done}
    os.makedirs(args.docs, exist_ok=True)
    bins = figure_4_18(done, runs, os.path.join(args.docs, "fig_4_18_full.png"), ", Table 4.4's grains")
    table = class_table(full_members, full, runs, bins)
    # R against time, and what each run took
    fig, ax = plt.subplots(figsize=(7.5, 4.4))
    facts = ["", "| product | fragments placed (thesis) | steps | run time [min] | threads | network, snapshots, checkpoints [% of the run] | first closed path [ms] | final R [ohm] | final R at 4.31e-5 ohm m [ohm] | CoT (end) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for m, name in full_members:
        if (m, name) not in done:
            facts.append(f"| {name} | {full[m]['status'] if m in full else 'not run'} |" + " |" * 8)
            continue
        folder = full[m]["folder"]
        s, cells = run_cells(folder)
        plot_r(ax, s, f"{name}, {s['particles'][0]:,.0f} fragments")
        # the last saved state re-solved at Table 4.4's resistivity (the mechanics do not depend on it)
        table_4_4_r = emdem.derived(folder, full[m]["kept"], "resistance_at_table_4_4_ohm", lambda: emdem.network(
            emdem.latest_checkpoint(folder), {MATERIAL[name]: TABLE_4_4_RHO})[1])
        cells[0] = f"{cells[0]} ({THESIS_FRAGMENTS[name]:,})"
        facts.append("| " + " | ".join([name] + cells[:-1] + [f"{table_4_4_r:.3g}", cells[-1]]) + " |")
    finish_r_axes(ax, "Products B and D alone, Table 4.4's grains, 1e-6 ohm m (cf. thesis Fig. 4.16); dotted: the turn starts")
    fig.tight_layout()
    fig.savefig(os.path.join(args.docs, "fig_4_16_full.png"), dpi=110)
    plt.close(fig)
    docs_blocks.generated(MD, "electroactivity-full", "\n".join(table + facts))

# --- Table 4.6's mixtures at full size: the same sweep's full-b and full-a families ---------------
MIXTURES = [("b0-full", "silica alone", 0), ("b1-full", "Product D", 5), ("b2-full", "Product D", 10),
            ("b3-full", "Product D", 20), ("b4-full", "Product D", 30), ("b5-full", "Product D", 50),
            ("a1-full", "Product B", 5), ("a2-full", "Product B", 10), ("a3-full", "Product B", 20),
            ("a4-full", "Product B", 30), ("a5-full", "Product B", 50),
            ("a5-full-base", "Product B", 50)]  # Table 4.6, % of the volume; the last under the base case's servo gain


def mixture(percent, product):
    return f"{percent} % {product}" if percent else "silica alone"


def grain_contacts(folder, material):
    """In a run's last network snapshot (the end of the turn): the grains of `material` (bonded
    clusters), how many of them touch another grain of it, the conducting contacts between two such
    grains, the current through those contacts summed, and the current from wheel to rail."""
    names = [m["name"] for m in tomllib.load(open(os.path.join(folder, "case.toml"), "rb"))["materials"]]
    last = emdem.read_pvd(os.path.join(folder, "branches.pvd"))[-1][1]
    b = emdem.read_vtp(last)
    p = emdem.read_vtp(last.replace("branches_", "particles_"))
    a, c = fabric.branch_ends(p, b)  # -1 at a wall's contact point
    both = (a >= 0) & (c >= 0)
    a, c = a[both], c[both]
    mat, cl = p["material"], p["cluster"]
    m = names.index(material)
    between = (mat[a] == m) & (mat[c] == m) & (cl[a] != cl[c]) & (cl[a] >= 0) & (cl[c] >= 0)
    grains = np.unique(cl[(mat == m) & (cl >= 0)])
    meeting = np.union1d(cl[a[between]], cl[c[between]])
    current = float(np.abs(b["current_A"][both][between]).sum())
    total = float(emdem.read_series(os.path.join(folder, "series.csv"))["current_A"][-1])
    return len(grains), len(meeting), int(between.sum()), current, total


mix_done = [x for x in MIXTURES if x[0] in full and full[x[0]]["status"] == "finished"]
if mix_done:
    rows = ["| member | mixture (Table 4.6, by volume) | fragments placed | steps | run time [min] | threads | network, snapshots, checkpoints [% of the run] | first closed path [ms] | final R [ohm] | CoT (end) |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.4))
    points = {}
    for m, product, percent in MIXTURES:
        if (m, product, percent) not in mix_done:
            rows.append(f"| {m} | {mixture(percent, product)} | {full[m]['status'] if m in full else 'not run'} |" + " |" * 7)
            continue
        s, cells = run_cells(full[m]["folder"])
        plot_r(ax1, s, f"{m}: {mixture(percent, product)}")
        rows.append("| " + " | ".join([m, mixture(percent, product)] + cells) + " |")
        r_end = s["resistance_ohm"][-1] if s["open_circuit"][-1] == 0 else np.nan
        if m.endswith("-base"):
            ax2.plot([percent], [r_end], "kx", ms=8, label=f"{m} (the base case's servo gain)")
            continue
        for fam in (["Product D", "Product B"] if percent == 0 else [product]):
            points.setdefault(fam, []).append((percent, r_end))
    finish_r_axes(ax1, "Table 4.6's mixtures at full size, 1e-6 ohm m (cf. thesis Fig. 4.32); dotted: the turn starts")
    for fam, mk in (("Product B", "o-"), ("Product D", "s-")):
        if fam in points:
            ax2.plot(*zip(*sorted(points[fam])), mk, label=f"emdem, {fam} + silica")
    ax2.plot([0], [58e3], "k*", ms=10, label="thesis, silica alone (58 kOhm)")
    finish_r_axes(ax2, "final resistance by mixture at full size (cf. thesis Fig. 4.33)")
    ax2.set_xlabel("conductive grains [% of the volume]")
    ax2.set_ylabel("final resistance [ohm]")
    fig.tight_layout()
    fig.savefig(os.path.join(args.docs, "fig_4_33_full.png"), dpi=110)
    plt.close(fig)
    # where the conductive grains meet one another at the end of the turn (paths from grain to grain)
    meet = []
    for m, product, percent in mix_done:
        if percent and not m.endswith("-base"):
            n, meeting, pairs, current, total = emdem.derived(
                full[m]["folder"], full[m]["kept"], "grain_contacts",
                lambda: list(grain_contacts(full[m]["folder"], MATERIAL[product])))
            meet.append(f"- {m}: {meeting} of its {n} {product} grains touch another {product} grain at the end, "
                        f"through {pairs} fragment contacts ({pairs / n:.1f} a grain), which carry {current:.3g} A "
                        f"summed of the {total:.4g} A from wheel to rail ({100 * current / total:.1f} %; "
                        f"{total / n:.0f} A a grain).")
    # against the reduced mixture placed from three seeds, under the base case's servo gain
    # (cases/hpt/load_check.toml's seed families) and, where run, under the full size's
    # (cases/hpt/reduction_check.toml's)
    placements = [("load_check", lambda mix: [f"{mix}-seed{k}" for k in (3, 4, 5)], "the base case's gain",
                   "the load check's placement lines"),
                  ("reduction_check", lambda mix: [f"{mix}-gain", f"{mix}-gain-seed4", f"{mix}-gain-seed5"],
                   "the full size's gain", "the reduction check's placement lines")]
    for m, product, percent in mix_done:
        against = []
        for folder, names, gain, where in placements:
            rows_of = sweep_rows(folder, series=False)
            group = [rows_of.get(name) for name in names(m[:-5])]
            if all(g is not None and g["status"] == "finished" for g in group):
                mean = float(np.mean([g["resistance_ohm_final"] for g in group]))
                r_full = full[m]["resistance_ohm_final"]
                against.append(f"{mean:.3g} ohm under {gain} ({100 * (r_full / mean - 1):+.0f} %; {where})")
        if against:
            meet.append(f"- {m}: {full[m]['resistance_ohm_final']:.3g} ohm against the mean of the reduced {m[:-5]} "
                        f"placed from three seeds, {' and '.join(against)}.")
    docs_blocks.generated(MD, "mixtures-full", "\n".join(rows + ([""] + meet if meet else [])))
elif full:
    print("cases/hpt/full_size.toml: no mixture member has finished yet")

# --- Fig. 4.35 at full size: the Product D mixtures (and D alone) re-solved for Table 4.7 ------------
D_FRACTIONS = [("b0-full", 0), ("b1-full", 5), ("b2-full", 10), ("b3-full", 20), ("b4-full", 30), ("b5-full", 50),
               ("D-full", 100)]
percent = dict(D_FRACTIONS)
heat_done = [m for m, _ in D_FRACTIONS if m in full and full[m]["status"] == "finished"]
if heat_done:
    grid, solves, seconds = heatmap.solve(
        [(m, emdem.latest_checkpoint(full[m]["folder"]), full[m]["resistance_ohm_final"], percent[m] > 0)
         for m in heat_done], kept=lambda m, compute: emdem.derived(full[m]["folder"], full[m]["kept"], "heatmap", compute))
    os.makedirs(os.path.join(args.out, FULL), exist_ok=True)
    heatmap.write_csv(os.path.join(args.out, FULL, "heatmap.csv"), grid, percent)
    lines = heatmap.table(grid, heat_done, percent, solves, seconds, "tools/plot_electroactivity.py",
                          lambda v: f"{v:.3g}")
    lines += [""] + heatmap.threshold_lines(grid, [m for m in heat_done if percent[m] > 0], percent, lambda v: f"{v:.3g}")
    missing = [m for m, _ in D_FRACTIONS if m not in heat_done]
    if missing:
        lines.append("Not finished yet, so not in the table: " + ", ".join(f"{m} ({percent[m]} %)" for m in missing) + ".")
    if len(heat_done) >= 3:  # a mixture between silica and D alone, or the map would only interpolate
        heatmap.figure(grid, heat_done, percent, os.path.join(args.docs, "fig_4_35_full.png"),
                       "Resistance by resistivity and fraction at full size (cf. thesis Fig. 4.35)")
    docs_blocks.generated(MD, "heatmap-full", "\n".join(lines))
