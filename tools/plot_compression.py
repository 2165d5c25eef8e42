#!/usr/bin/python3
"""The compression test's figures and tables in docs/hpt-electric.md (thesis ch. 4.6.2, Figs. 4.23,
4.24) from the outputs of
    emdem sweep cases/compression/table_4_5.toml
Run
    /usr/bin/python3 tools/plot_compression.py [--out OUT] [--docs DOCS] [--partial-to-docs]
It writes fig_4_23.png (R against the face load, 4 mm slice) and fig_4_24.png (final R against
% Product D, both slices and every placement) and the <!-- generated:compression --> and
<!-- generated:comparison-compression --> blocks: the members' table, and the slice check set
beside the spread of one slice between placements of the grains (seeds). A figure whose runs
have not all finished goes to OUT/table_4_5/partial/ instead of the docs, unless --partial-to-docs.
Every finished member is kept in RESULTS/table_4_5/MEMBER (emdem.kept) and read from there where
out/ lacks it."""
import argparse
import math
import os
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "python"))
import docs_blocks  # noqa: E402
import emdem  # noqa: E402
import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--out", default="out", help="folder holding table_4_5/ (the sweep's out)")
ap.add_argument("--docs", default="docs/hpt-electric", help="folder of the figures")
ap.add_argument("--results", default="results", help="where finished members are kept (emdem.kept)")
ap.add_argument("--partial-to-docs", action="store_true", help="write figures of unfinished sweeps to the docs too")
args = ap.parse_args()

COMP = os.path.join(args.out, "table_4_5")
MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "hpt-electric.md")
comp = emdem.sweep_members(args.out, args.results, "table_4_5")
if not comp:
    sys.exit(f"{os.path.join(COMP, 'summary.csv')} not found: run emdem sweep cases/compression/table_4_5.toml first")
C_PERCENT = {"c0": 0, "c5": 5, "c10": 10, "c20": 20, "c30": 30, "c50": 50, "c100": 100}
MEASURED = {0: 55e3, 5: 220.0}  # ohm, Fig. 4.24 (text of ch. 4.6.2.4)
SLICE4 = list(C_PERCENT)
SLICE6 = [m + "-6mm" for m in ("c0", "c5", "c30", "c100")]
fmt_ohm = docs_blocks.fmt_ohm


def parse(m):
    """(mixture, slice) of a member name such as c30, c30-6mm, c30-s7 or c30-6mm-s6."""
    parts = m.split("-")
    return parts[0], "6 mm" if "6mm" in parts else "4 mm"


def done(m):
    return m in comp and comp[m]["status"] == "finished"


def run_dir(m):
    return comp[m]["folder"]


def seed(m):
    """The placement seed the member ran with (from the case it wrote)."""
    with open(os.path.join(run_dir(m), "case.toml"), "rb") as f:
        return tomllib.load(f)["simulation"]["seed"]


def final(m):
    return comp[m]["face_resistance_ohm_final"]


def geomean(v):
    return math.exp(sum(math.log(x) for x in v) / len(v))


def figure_path(name, members):
    return docs_blocks.figure_path(name, all(done(m) for m in members), args.docs, os.path.join(COMP, "partial"),
                                   args.partial_to_docs)


def save(fig, name, members):
    fig.tight_layout()
    fig.savefig(figure_path(name, members), dpi=110)
    plt.close(fig)


# --- Fig. 4.23: R against load, the 4 mm slice -----------------------------------------------------
fig, ax = plt.subplots(figsize=(7.5, 4.6))
for m in SLICE4:
    if not done(m):
        continue
    s = emdem.read_series(os.path.join(run_dir(m), "series.csv"))
    ok = (s["open_circuit"] == 0) & (s["face_load_N"] > 0)
    ax.plot(s["face_load_N"][ok] / 1e3, s["face_resistance_ohm"][ok], label=f"{C_PERCENT[m]} % Product D", lw=1.2)
ax.set_yscale("log")
ax.set_xlabel("load on the 35 mm piston face [kN] (model pressure x 100 x face)")
ax.set_ylabel("resistance piston-base [ohm]")
ax.set_title("Compression test, 4 mm slice (cf. thesis Fig. 4.23): ramp to 577 kN, then held", fontsize=9)
ax.legend(fontsize=7)
save(fig, "fig_4_23.png", SLICE4)

# --- Fig. 4.24: final R against % Product D, both slices, every placement ------------------------
others = [m for m in comp if m not in SLICE4 + SLICE6]  # the other placements
fig, ax = plt.subplots(figsize=(6.5, 4.4))
for fam, lab, mk in ((SLICE4, "emdem, 4 mm slice", "o-"), (SLICE6, "emdem, 6 mm slice", "s--")):
    pts = [(C_PERCENT[parse(m)[0]], final(m)) for m in fam if done(m)]
    if pts:
        ax.plot(*zip(*pts), mk, label=lab)
for sl, mk in (("4 mm", "o"), ("6 mm", "s")):
    pts = [(C_PERCENT[parse(m)[0]], final(m)) for m in others if done(m) and parse(m)[1] == sl]
    if pts:
        ax.plot(*zip(*pts), mk, mfc="none", color="grey", label=f"emdem, {sl} slice, other placements")
ax.plot(list(MEASURED), list(MEASURED.values()), "k*", ms=10, label="thesis, measured (55 kOhm, 220 Ohm)")
ax.set_yscale("log")
ax.set_xlabel("Product D [% of the mass]")
ax.set_ylabel("final resistance [ohm]")
ax.set_title("Compression test at 577 kN (cf. thesis Fig. 4.24)", fontsize=9)
ax.legend(fontsize=7)
save(fig, "fig_4_24.png", list(comp))

# --- the members' table ----------------------------------------------------------------------------
head = ["member", "Product D [% of mass]", "slice", "seed", "status", "particles", "final face load [kN]",
        "layer height (end) [mm]", "final R of the face [ohm]", "measured [ohm]", "run time [s]"]
out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
for m in SLICE4 + SLICE6 + others:
    if m not in comp:
        continue
    r = comp[m]
    mix, sl = parse(m)
    pc = C_PERCENT[mix]
    if not done(m):
        out.append(f"| {m} | {pc} | {sl} | | {r['status']} |" + " |" * (len(head) - 5))
        continue
    total = emdem.read_run_log(run_dir(m))[0]
    out.append("| " + " | ".join([
        m, str(pc), sl, str(seed(m)), "finished", f"{r['particles_final']:.0f}", f"{r['face_load_N_final'] / 1e3:.0f}",
        f"{r['layer_height_m_final'] * 1e3:.2f}", fmt_ohm(final(m)),
        fmt_ohm(MEASURED[pc]) if pc in MEASURED else "—", f"{total:.0f}" if total else "—"]) + " |")
docs_blocks.generated(MD, "compression", "\n".join(out))

# --- the numbers the explanations in the docs refer to ------------------------------------------
lines = []
if done("c0"):
    lines.append(f"- Compression test, silica alone: {fmt_ohm(final('c0'))} ohm over the face (measured about 55 kOhm).")
    first = [m for m in SLICE4 if done(m) and m != "c0" and final(m) < 1e-3 * final("c0")]
    if first:
        lines.append(f"- Compression test: in the 4 mm slice the Product D grains first connect piston to base at "
                     f"{C_PERCENT[first[0]]} % ({fmt_ohm(final(first[0]))} ohm); below that the layer conducts "
                     f"through the silica.")
for m in SLICE6:
    base = parse(m)[0]
    if done(m) and done(base):
        lines.append(f"- Slice check, {C_PERCENT[base]} % Product D: the 6 mm slice gives {fmt_ohm(final(m))} ohm against "
                     f"the 4 mm slice's {fmt_ohm(final(base))} ohm ({100 * (final(m) / final(base) - 1):+.0f} %).")
# every placement of a mixture on one slice: how far the placements alone spread the answer
groups = {}
for m in comp:
    if done(m):
        groups.setdefault(parse(m), []).append(m)
for (mix, sl), ms in sorted(groups.items(), key=lambda kv: (C_PERCENT[kv[0][0]], kv[0][1])):
    if len(ms) < 2:
        continue
    vals = sorted(final(m) for m in ms)
    conducting = [v for v in vals if v < 1e-3 * final("c0")] if done("c0") else vals
    text = ", ".join(fmt_ohm(v) for v in vals)
    if len(conducting) == len(vals):
        spread = f"geometric mean {fmt_ohm(geomean(vals))} ohm, largest over smallest {vals[-1] / vals[0]:.2f}"
    else:
        spread = f"{len(conducting)} of {len(vals)} placements connect piston and base through Product D"
    lines.append(f"- Placements, {C_PERCENT[mix]} % Product D on the {sl} slice ({len(vals)} seeds): {text} ohm; {spread}.")
# the slices set side by side where both have several placements that all conduct through Product D
for mix in C_PERCENT:
    four, six = groups.get((mix, "4 mm"), []), groups.get((mix, "6 mm"), [])
    if len(four) >= 2 and len(six) >= 2 and done("c0") and all(final(m) < 1e-3 * final("c0") for m in four + six):
        g4, g6 = geomean([final(m) for m in four]), geomean([final(m) for m in six])
        lines.append(f"- Slice check over the placements, {C_PERCENT[mix]} % Product D: the 6 mm slice's geometric mean "
                     f"over the 4 mm slice's {g6 / g4:.2f} ({len(six)} and {len(four)} seeds).")
docs_blocks.generated(MD, "comparison-compression", "\n".join(lines))
