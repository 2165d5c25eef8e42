#!/usr/bin/python3
"""The HPT figures and tables of docs/hpt.md from the sweeps' outputs. Run
    emdem sweep cases/hpt/speed_check.toml
    emdem sweep cases/hpt/table_3_2.toml
    emdem sweep cases/hpt/fsd_shape.toml
    emdem sweep cases/hpt/scaling.toml
    mkdir -p out/hpt_c2; build/emdem run cases/hpt_c2.toml > out/hpt_c2/log.txt   (1 deg/s: hours)
then
    /usr/bin/python3 tools/plot_hpt.py [OUT_DIR] [DOCS_DIR] [--partial-to-docs]
Writes docs/hpt/speed_check.png, docs/hpt/fig_3_2.png, fig_3_5.png, fig_3_7.png, fig_3_9.png,
fig_3_13.png, fig_3_19_3_20.png and the tables between docs/hpt.md's <!-- generated:... --> markers, for what has finished.
A figure of a family whose members have not all finished goes to OUT_DIR/SWEEP/partial/
instead of the docs, unless --partial-to-docs; the tables say which members are missing. Every
finished sweep member is kept in results/SWEEP/MEMBER (emdem.kept: its summary row, its series
one row in ten, and the overlaps this tool measures in its last snapshot) and read from there
where OUT_DIR lacks it."""
import argparse
import csv
import functools
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python"))
import docs_blocks  # noqa: E402
import emdem  # noqa: E402
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("out", nargs="?", default="out", help="folder of the sweeps' outputs")
ap.add_argument("docs", nargs="?", default="docs/hpt", help="folder of the figures")
ap.add_argument("--partial-to-docs", action="store_true", help="write figures of unfinished families to the docs too")
ap.add_argument("--results", default="results", help="where finished members are kept (emdem.kept)")
args = ap.parse_args()
OUT, DOCS = args.out, args.docs
MD = os.path.join(os.path.dirname(os.path.abspath(DOCS)), "hpt.md")
os.makedirs(DOCS, exist_ok=True)


def text(v):
    """A summary value back as summary.csv writes it ('' for none, whole numbers without a point)."""
    if v is None:
        return ""
    if isinstance(v, float):
        return str(int(v)) if v.is_integer() else repr(v)
    return v


@functools.cache
def summary(sweep):
    """The sweep's members, out/'s and the kept ones (emdem.sweep_members; the series kept one row
    in ten), as text rows as summary.csv has them, each with its run's 'folder' and 'kept'; read
    (and kept) once per sweep."""
    members = emdem.sweep_members(OUT, args.results, sweep, full_from_stage=math.inf, every=10)
    return [{k: v if k in ("folder", "kept") else text(v) for k, v in r.items()} for r in members.values()]


def series_rows(folder):
    """The rows of the run's series as text (series.csv, or a kept run's series.csv.gz)."""
    with emdem.open_series(os.path.join(folder, "series.csv")) as f:
        return list(csv.DictReader(f))


def series(folder):
    """The run's rows of the turn (the sweep at ERF_avg begun)."""
    return [r for r in series_rows(folder) if float(r["sweep_m"]) > 1e-6]


def num(row, key, scale=1.0, fmt="{:.3g}"):
    v = row.get(key, "")
    return fmt.format(float(v) * scale) if v not in ("", "nan") else "—"


def family_figure(rows, sweep, family, name, title, thesis_note):
    members = [r for r in rows if r["family"] == family and r["status"] == "finished" and r["rows"] != "0"]
    if not members:
        return False
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for r in members:
        s = series(r["folder"])
        x = [float(q["sweep_m"]) * 1e3 for q in s]
        line, = ax1.plot(x, [float(q["cot"]) for q in s], label=f"{r['member']}: {shown(r['value'])}")
        ax2.plot(x, [float(q["fragments_in_bin"]) for q in s], color=line.get_color())
        if r.get("thesis_cot"):
            ax1.axhline(float(r["thesis_cot"]), color=line.get_color(), ls="--", lw=1)
    ax1.set_xlabel("sweep at ERF_avg [mm]")
    ax1.set_ylabel("coefficient of traction (eq. 3.2)")
    ax1.set_title(title, fontsize=10)
    ax1.legend(fontsize=7)
    ax1.set_ylim(bottom=0)
    ax2.set_xlabel("sweep at ERF_avg [mm]")
    ax2.set_ylabel("fragments in the annular bin")
    ax2.set_title(thesis_note, fontsize=9)
    fig.tight_layout()
    complete = all(r["status"] == "finished" for r in rows if r["family"] == family)
    fig.savefig(docs_blocks.figure_path(name, complete, DOCS, os.path.join(OUT, sweep, "partial"), args.partial_to_docs),
                dpi=110)
    plt.close(fig)
    return True


def shown(value):
    """A member's value as the docs show it: a Voro-Pack template by its shape only."""
    if value.startswith("{") and "shape = '" in value:
        return value.split("shape = '")[1].split("'")[0].replace(";", ",")
    return value


def lost(r):
    """Fragments that left the domain (squeezed out of the nip and fallen off the specimens)."""
    if r.get("particles_max", "") in ("", "nan"):
        return "—"
    return f"{float(r['particles_max']) - float(r['particles_final']):.0f}"


def family_table(rows, family, sweep, extra=()):
    head = ["member", "value", "run", "CoT mean", "CoT max", "CoT at 0.4 mm", "fragments in bin (end)",
            "broken bonds (end)", "lost in the turn", "ERF_avg [mm]", "inertial number (max)"] + [e[0] for e in extra] + [
            "run time of the last (re)start [s]"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        if r["family"] != family:
            continue
        if r["status"] != "finished":
            out.append(f"| {r['member']} | {shown(r['value'])} | {r['status']} |" + " |" * (len(head) - 3))
            continue
        if r["rows"] == "0":  # the rail never turned with fragments in the bin
            all_rows = series_rows(r["folder"])
            first, last = int(all_rows[0]["particles"]), int(all_rows[-1]["particles"])
            out.append(f"| {r['member']} | {shown(r['value'])} | {r['run']} | failed: {first - last} of {first} fragments "
                       f"left the domain during loading |" + " |" * (len(head) - 4))
            continue
        secs = emdem.read_run_log(r["folder"])[0]
        cells = [r["member"], shown(r["value"]), r["run"], num(r, "cot_mean"), num(r, "cot_max"), num(r, "cot_final"),
                 num(r, "fragments_in_bin_final", fmt="{:.0f}"), num(r, "broken_bonds_final", fmt="{:.0f}"),
                 lost(r),
                 num(r, "erf_avg_m_final", 1e3, "{:.2f}"), num(r, "inertial_number_max", fmt="{:.2g}")]
        cells += [e[1](r) for e in extra]
        cells.append(f"{secs:.0f}" if secs else "—")
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


# the thesis' own turning speed, 1 deg/s: cases/hpt_c2.toml run to its end
# (mkdir -p out/hpt_c2; build/emdem run cases/hpt_c2.toml > out/hpt_c2/log.txt), kept one row in
# ten (emdem.case_run) with its CoT mean and largest inertial number over every row of the turn
ref_folder, ref_kept = emdem.case_run(OUT, args.results, "hpt_c2", full_from_stage=math.inf, every=10)
reference = series(ref_folder) if ref_folder else None


def turn_measures():
    cots = [float(q["cot"]) for q in reference]
    return {"cot_mean": sum(cots) / len(cots), "inertial_number_max": max(float(q["inertial_number"]) for q in reference)}


if reference:  # its CoT at the end of the sweep and over it
    ref_measures = emdem.derived(ref_folder, ref_kept, "turn", turn_measures)
    ref_end, ref_mean = float(reference[-1]["cot"]), ref_measures["cot_mean"]


def deg_per_s(r):
    """A speed-check member's turning speed, from its value ("50 deg/s")."""
    return float(r["value"].split()[0])


# the speed check: c.2 at several turning speeds, and one with little contact damping
checks = summary("speed_check")
speed = sorted((r for r in checks if r["family"] == "speed"), key=deg_per_s)
if speed and any(r["status"] == "finished" for r in speed):
    done = {r["value"]: r for r in speed if r["status"] == "finished"}
    speeds = [(deg_per_s(r), r) for r in done.values()]
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(15, 4.2))
    for _, r in speeds:
        s = series(r["folder"])
        x = [float(q["sweep_m"]) * 1e3 for q in s]
        ax1.plot(x, [float(q["cot"]) for q in s], label=r["value"])
        ax2.plot(x, [float(q["inertial_number"]) for q in s], label=r["value"])
    if reference:
        x = [float(q["sweep_m"]) * 1e3 for q in reference]
        ax1.plot(x, [float(q["cot"]) for q in reference], color="k", lw=1.2, label="1 deg/s (hpt_c2)")
        ax2.plot(x, [float(q["inertial_number"]) for q in reference], color="k", lw=1.2, label="1 deg/s (hpt_c2)")
    ax1.set_xlabel("sweep at ERF_avg [mm]")
    ax1.set_ylabel("coefficient of traction")
    ax1.set_title("Case c.2 turned at several speeds", fontsize=10)
    ax1.legend(fontsize=8)
    ax2.set_xlabel("sweep at ERF_avg [mm]")
    ax2.set_ylabel("inertial number of the layer")
    ax2.set_yscale("log")
    ax2.legend(fontsize=8)
    # CoT against the turning speed: where a faster turn starts to change it
    pts = ([(1.0, ref_end, ref_mean)] if reference else []) + [
        (x, float(r["cot_final"]), float(r["cot_mean"])) for x, r in speeds]
    ax3.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label="CoT at 0.4 mm")
    ax3.plot([p[0] for p in pts], [p[2] for p in pts], "s--", label="CoT mean over the sweep")
    ax3.set_xscale("log")
    ax3.set_xlabel("turning speed of the rail [deg/s]")
    ax3.set_ylabel("coefficient of traction")
    ax3.set_title("CoT against turning speed (1 deg/s: hpt_c2)", fontsize=10)
    ax3.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(docs_blocks.figure_path("speed_check.png", all(r["status"] == "finished" for r in speed), DOCS,
                                        os.path.join(OUT, "speed_check", "partial"), args.partial_to_docs), dpi=110)
    plt.close(fig)
    lines = [family_table(speed, "speed", "speed_check")]
    if reference:
        # each speed against the thesis' own, measured: the bias a faster turn carries
        end, mean = ref_end, ref_mean
        secs = emdem.read_run_log(ref_folder)[0]
        lines.append(f"\nThe thesis' own speed, cases/hpt_c2.toml at 1 deg/s: CoT at 0.4 mm {end:.3f}, CoT mean {mean:.3f}, "
                     f"largest inertial number {ref_measures['inertial_number_max']:.2g}, fragments in the "
                     f"bin at the end {float(reference[-1]['fragments_in_bin']):.0f}" +
                     (f"; {int(reference[-1]['step']):,} steps in {secs:.0f} s." if secs else "."))
        for _, r in speeds:
            d_end, d_mean = float(r["cot_final"]) - end, float(r["cot_mean"]) - mean
            lines.append(f"\n{r['value']} against 1 deg/s: CoT at 0.4 mm {d_end:+.3f} ({100 * d_end / end:+.1f} %), "
                         f"CoT mean {d_mean:+.3f} ({100 * d_mean / mean:+.1f} %).")
    elif len(speeds) >= 2:
        # without the 1 deg/s run: the slowest member as the reference
        ref = speeds[0][1]
        for _, r in speeds[1:]:
            d_end = float(r["cot_final"]) - float(ref["cot_final"])
            lines.append(f"\n{r['value']} against {ref['value']}: CoT at 0.4 mm {d_end:+.3f} "
                         f"({100 * d_end / float(ref['cot_final']):+.1f} %).")
    if speeds:
        imax = max(float(r["inertial_number_max"]) for _, r in speeds)
        lines.append(f"\nLargest inertial number of the layer: {imax:.2g} (at {speeds[-1][0]:g} deg/s).")
    # the same turn with almost no contact damping: how much of a faster turn's CoT is viscous
    damped = next((r for r in checks if r["family"] == "damping" and r["status"] == "finished"), None)
    if damped and "100 deg/s" in done:
        a, b = float(damped["cot_final"]), float(done["100 deg/s"]["cot_final"])
        am, bm = float(damped["cot_mean"]), float(done["100 deg/s"]["cot_mean"])
        lines.append(f"\n100 deg/s with restitution {float(damped['value']):g} instead of 0.8 (member {damped['member']}): "
                     f"CoT at 0.4 mm {a:.3f} against {b:.3f} ({100 * (a - b) / b:+.1f} %), CoT mean {am:.3f} against "
                     f"{bm:.3f} ({100 * (am - bm) / bm:+.1f} %).")
    # the same case as Table 3.2's c.2: equal when made by the same build, otherwise apart by round-off
    c2 = next((r for r in summary("table_3_2") if r["member"] == "c.2" and r["status"] == "finished"), None)
    if c2 and "100 deg/s" in done:
        a, b = float(c2["cot_final"]), float(done["100 deg/s"]["cot_final"])
        lines.append(f"\nThe same case run as c.2 in the Table 3.2 sweep: CoT at 0.4 mm {a:.3f} against {b:.3f} here "
                     f"({100 * (a - b) / b:+.1f} %).")
    docs_blocks.generated(MD, "speed", "\n".join(lines))

fsd = summary("fsd_shape")
if fsd:
    family_figure(fsd, "fsd_shape", "fsd", "fig_3_19_3_20.png", "Voro-Pack grains (thesis Figs. 3.19, 3.20, dashed)",
                  "thesis: 0.37 (sphere), 0.35 / 0.39 / 0.39 (compact / elongated / flat)")
    docs_blocks.generated(MD, "family_fsd", family_table(fsd, "fsd", "fsd_shape",
                                                        (("thesis CoT", lambda r: num(r, "thesis_cot")),)))

scaling = summary("scaling")
if scaling:
    family_figure(scaling, "scaling", "scaling", "fig_3_2.png", "Scaled and actual sand (thesis Fig. 3.2, dashed)",
                  "thesis: the scaled sand's CoT 0.04 below the actual sand's")
    lines = [family_table(scaling, "scaling", "scaling", (("thesis CoT", lambda r: num(r, "thesis_cot")),))]
    done = {r["member"]: r for r in scaling if r["status"] == "finished" and r["cot_final"] not in ("", "nan")}
    for m in ("actual", "actual-bonds"):
        if m in done and "scaled" in done:
            a, b = float(done[m]["cot_final"]), float(done["scaled"]["cot_final"])
            lines.append(f"\n{m} against scaled: CoT at 0.4 mm {a:.3f} against {b:.3f} ({a - b:+.3f}); broken bonds "
                         f"{float(done[m]['broken_bonds_final']):.0f} against {float(done['scaled']['broken_bonds_final']):.0f}; "
                         f"largest inertial number {float(done[m]['inertial_number_max']):.2g} against "
                         f"{float(done['scaled']['inertial_number_max']):.2g}.")
    docs_blocks.generated(MD, "family_scaling", "\n".join(lines))

rows = summary("table_3_2")
if rows:
    figures = (("a", "fig_3_5.png", "Bond strength (Table 3.2 a.1-a.7; thesis Fig. 3.5)",
                "thesis: CoT hardly changes with bond strength"),
               ("b", "fig_3_7.png", "Bond stiffness (Table 3.2 b.1-b.7; thesis Fig. 3.7)",
                "thesis: fragments in the bin fall during torsion above 5e10 N/m3"),
               ("c", "fig_3_9.png", "Grain diameter (Table 3.2 c.1-c.4; thesis Fig. 3.9e)",
                "thesis: CoT falls as the grains grow"),
               ("d", "fig_3_13.png", "Number of grains (Table 3.2 d.1-d.3; thesis Fig. 3.13d, dashed)",
                "thesis: 0.30, 0.21, 0.15 for 4, 8, 16 grains"))
    for family, name, title, note in figures:
        family_figure(rows, "table_3_2", family, name, title, note)
    thesis_erf = ("thesis ERF_avg [mm]", lambda r: num(r, "thesis_erf_avg_m", 1e3, "{:.2f}"))
    thesis_cot = ("thesis CoT", lambda r: num(r, "thesis_cot"))
    docs_blocks.generated(MD, "family_a", family_table(rows, "a", "table_3_2"))
    docs_blocks.generated(MD, "family_b", family_table(rows, "b", "table_3_2"))
    docs_blocks.generated(MD, "family_c", family_table(rows, "c", "table_3_2", (thesis_erf,)))
    docs_blocks.generated(MD, "family_d", family_table(rows, "d", "table_3_2", (thesis_cot, thesis_erf)))

    def finals(family):
        return [(r["member"], float(r["cot_final"])) for r in rows
                if r["family"] == family and r["status"] == "finished" and r["cot_final"] not in ("", "nan")]

    def spread(family):
        f = finals(family)
        if len(f) < 2:
            return "not run yet"
        lo, hi = min(f, key=lambda m: m[1]), max(f, key=lambda m: m[1])
        return f"{len(f)} members: CoT at 0.4 mm from {lo[1]:.3f} ({lo[0]}) to {hi[1]:.3f} ({hi[0]})"

    def listed(family):
        f = finals(family)
        return ", ".join(f"{v:.3f} ({m})" for m, v in f) if f else "not run yet"

    stale = [r["member"] for r in rows if r["family"] == "c" and r["status"] == "finished" and r["cot_final"] in ("", "nan")]
    claims = ["| thesis (ch. 3) | emdem (100 deg/s, CoT at the end of the 0.4 mm sweep) |", "|---|---|",
              f"| CoT insensitive to bond strength 1e7-1e10 Pa (Fig. 3.5) | {spread('a')} |",
              f"| bond stiffness matters more than strength (Fig. 3.7) | {spread('b')} |",
              f"| CoT falls as grains grow, 0.83-2 mm (Fig. 3.9e) | {listed('c')}" +
              (f"; {', '.join(stale)} failed (see below)" if stale else "") + " |",
              f"| CoT about 0.30 / 0.21 / 0.15 with 4 / 8 / 16 grains (ch. 3.5) | {listed('d')} |"]
    docs_blocks.generated(MD, "claims", "\n".join(claims))

# How far the scaled sand's contacts overlap at the end of the turn (the last snapshot of each
# finished Table 3.2 member): the fragment pairs' overlap over the smaller radius.
import glob  # noqa: E402
import numpy as np  # noqa: E402
import emdem.fabric as fabric  # noqa: E402
if rows:
    over = []
    def overlaps(folder):
        """Median, 90th percentile and largest overlap over the smaller radius in the run's last
        snapshot (None without one)."""
        snaps = sorted(glob.glob(os.path.join(folder, "contacts_*.vtp")))
        if not snaps:
            return None
        f = fabric.overlaps(emdem.read_vtp(snaps[-1].replace("contacts_", "particles_")), emdem.read_vtp(snaps[-1]))
        return [float(np.median(f)), float(np.percentile(f, 90)), float(f.max())] if len(f) else None

    for r in rows:  # each run once (members that are one case share the run folder)
        if r["status"] != "finished" or r["run"] != r["member"]:
            continue
        got = emdem.derived(r["folder"], r["kept"], "overlaps", lambda: overlaps(r["folder"]))
        if got:
            over.append((r["member"], *got))
    if over:
        worst = max(over, key=lambda o: o[3])
        c2_run = next((r["run"] for r in rows if r["member"] == "c.2"), "c.2")
        c2 = next((o for o in over if o[0] == c2_run), worst)
        docs_blocks.generated(MD, "overlaps",
                              f"In the last snapshot of c.2 the fragment pairs overlap by {c2[1]:.2f} of the smaller radius "
                              f"(median), {c2[2]:.2f} (90th percentile) and {c2[3]:.2f} at most; over the {len(over)} finished "
                              f"runs of Table 3.2 (its distinct cases) the largest is {worst[3]:.2f} ({worst[0]}).")
