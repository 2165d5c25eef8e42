#!/usr/bin/python3
"""The figures and tables of docs/hpt-electric.md (thesis ch. 4.5, 4.6.3) from the outputs of
    emdem sweep cases/hpt/mixtures.toml
Run
    /usr/bin/python3 tools/plot_hpt_electric.py [--out OUT] [--docs DOCS] [--partial-to-docs]
It re-solves the network of each mixture's final state for the resistivities of Table 4.7 with
`emdem network CHECKPOINT --resistivity productD=...` (the electrical model does not act on the
mechanics, so the saved states serve every resistivity) and writes heatmap.csv beside the runs.
A figure whose runs have not all finished goes to OUT/mixtures/partial/ instead of the docs,
unless --partial-to-docs is given; the tables in the docs say which members are missing. Every
finished member is kept in RESULTS/mixtures/MEMBER (emdem.kept, with what this tool derives from
its checkpoints) and read from there where out/ lacks it; the potential figure (Figs. 4.15, 4.30)
needs the runs' snapshots and is left as it is when they are gone."""
import argparse
import math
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
import heatmap  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--out", default="out", help="folder holding mixtures/ (the sweep's out)")
ap.add_argument("--docs", default="docs/hpt-electric", help="folder of the figures")
ap.add_argument("--results", default="results", help="where finished members are kept (emdem.kept)")
ap.add_argument("--emdem", default=os.path.join(os.path.dirname(HERE), "build", "emdem"))
ap.add_argument("--partial-to-docs", action="store_true", help="write figures of unfinished sweeps to the docs too")
args = ap.parse_args()

SWEEP = os.path.join(args.out, "mixtures")
MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "hpt-electric.md")
ANNULUS = math.pi * (9e-3 ** 2 - 5.25e-3 ** 2)  # m^2, the contact annulus
RHO = {"silica": 5.56e6, "conductive": 1e-6}  # ohm m, the sweep's resistivities (ch. 4.6.3.1)
THRESHOLD = 10.0  # ohm, good electrical contact (ch. 4.6.3.4)

rows = emdem.sweep_members(args.out, args.results, "mixtures")
if not rows:
    sys.exit(f"{os.path.join(SWEEP, 'summary.csv')} not found: run emdem sweep cases/hpt/mixtures.toml first")
B_FAMILY = ["b0", "b1", "b2", "b3", "b4", "b5", "b6"]
A_FAMILY = ["b0", "a1", "a2", "a3", "a4", "a5", "a6"]
PERCENT = {"b0": 0, "b1": 5, "b2": 10, "b3": 20, "b4": 30, "b5": 50, "b6": 100,
           "a1": 5, "a2": 10, "a3": 20, "a4": 30, "a5": 50, "a6": 100}


def finished(m):
    return m in rows and rows[m]["status"] == "finished"


def run_dir(m):
    return rows[m]["folder"]


def series(m):
    return emdem.read_series(os.path.join(run_dir(m), "series.csv"))


def save(fig, *where):
    """A finished figure laid out and written where figure_path(*where) says."""
    fig.tight_layout()
    fig.savefig(figure_path(*where), dpi=110)
    plt.close(fig)


def figure_path(name, members, done=None, folder=None):
    """Where a figure goes: the docs when all its members finished (or when asked), else the
    sweep's partial/ folder."""
    done = done or finished
    return docs_blocks.figure_path(name, all(done(m) for m in members), args.docs,
                                   os.path.join(folder or SWEEP, "partial"), args.partial_to_docs)


def network(ckpt, resistivity=None):
    """(open, resistance) of a saved state, optionally with both conductive products' resistivity
    replaced (a case holds at most one of them)."""
    return emdem.network(ckpt, None if resistivity is None else {"productD": resistivity, "productB": resistivity}, args.emdem)


def checkpoints(m):
    """(time, path) of the saved states of member m, in time order."""
    s = series(m)
    t_of_step = dict(zip(s["step"].astype(int), s["time_s"]))
    out = []
    for f in sorted(os.listdir(run_dir(m))):
        if f.startswith("checkpoint_") and f.endswith(".bin"):
            step = int(f[len("checkpoint_"):-4])
            if step in t_of_step:
                out.append((t_of_step[step], os.path.join(run_dir(m), f)))
    return out


def plot_resistance(ax, m, label, color=None):
    s = series(m)
    r = np.where(s["open_circuit"] == 1, np.nan, s["resistance_ohm"])
    line, = ax.plot(s["time_s"] * 1e3, r, label=label, color=color, lw=1.2)
    closed = s["time_s"][s["open_circuit"] == 0]
    if len(closed):  # the first closed path, and the start of the turn
        ax.plot([closed[0] * 1e3], [r[s["open_circuit"] == 0][0]], "o", ms=3, color=line.get_color())
    turn = s["time_s"][s["stage"] >= 2]
    if len(turn):
        ax.axvline(turn[0] * 1e3, color=line.get_color(), ls=":", lw=0.8)
    return line


def gap(m):
    """Wheel-rail distance at the end of the run (m)."""
    return emdem.wall_gap(run_dir(m), "wheel", "rail")[-1]


fmt_ohm = docs_blocks.fmt_ohm


# --- Fig. 4.16: the single products and the silica alone, R against time ------------------------
singles = [("b0", "silica (43 grains)"), ("b6", "Product D (180 grains)"), ("a6", "Product B (1,051 grains)")]
single_lines = []
if any(finished(m) for m, _ in singles):
    fig, ax = plt.subplots(figsize=(7.5, 4.4))
    for m, lab in singles:
        if not finished(m):
            continue
        rho = "5.56e6" if m == "b0" else "1e-6"
        line = plot_resistance(ax, m, f"{lab}, {rho} ohm m")
        if m != "b0":  # Table 4.4's resistivity of the products, from the saved states
            pts = emdem.derived(run_dir(m), rows[m]["kept"], "saved_states_at_table_4_4", lambda: [
                [t, r] for t, (op, r) in ((t, network(p, 4.31e-5)) for t, p in checkpoints(m)) if not op])
            ax.plot([t * 1e3 for t, _ in pts], [r for _, r in pts], "s", ms=3, mfc="none", color=line.get_color(),
                    label=f"{lab}, 4.31e-5 ohm m (saved states)")
            if pts:
                single_lines.append((lab, pts[-1][1]))
    ax.set_yscale("log")
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("resistance wheel-rail [ohm]")
    ax.axhline(THRESHOLD, color="grey", lw=0.8, ls="--")
    ax.set_title("Single materials (cf. thesis Fig. 4.16); dot: first closed path, dotted: the rail starts to turn",
                 fontsize=9)
    ax.legend(fontsize=7, loc="center right")
    save(fig, "fig_4_16.png", [m for m, _ in singles])

# --- Fig. 4.32: the mixtures, R against time ------------------------------------------------------
fig, axes = plt.subplots(1, 2, figsize=(12, 4.4), sharey=True)
for ax, fam, name in ((axes[0], A_FAMILY, "Product B"), (axes[1], B_FAMILY, "Product D")):
    for m in fam:
        if finished(m):
            plot_resistance(ax, m, f"{m}: {PERCENT[m]} % {name}" if PERCENT[m] else f"{m}: silica alone")
    ax.set_yscale("log")
    ax.axhline(THRESHOLD, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("time [ms]")
    ax.set_title(f"{name} + silica by volume (cf. thesis Fig. 4.32)", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
axes[0].set_ylabel("resistance wheel-rail [ohm]")
save(fig, "fig_4_32.png", A_FAMILY + B_FAMILY)

# --- Fig. 4.33: final resistance against the conductive fraction --------------------------------
fig, ax = plt.subplots(figsize=(6.5, 4.4))
for fam, name, mk in ((A_FAMILY, "Product B", "o-"), (B_FAMILY, "Product D", "s-")):
    pts = [(PERCENT[m], rows[m]["resistance_ohm_final"]) for m in fam if finished(m)]
    if pts:
        ax.plot(*zip(*pts), mk, label=f"emdem, {name}")
ax.plot([0], [58e3], "k*", ms=10, label="thesis, silica alone (58 kOhm)")
ax.axhline(THRESHOLD, color="grey", lw=0.8, ls="--", label="10 ohm")
ax.set_yscale("log")
ax.set_xlabel("conductive grains [% of the volume]")
ax.set_ylabel("final resistance [ohm]")
ax.set_title("Final resistance by mixture (cf. thesis Fig. 4.33), 1e-6 ohm m", fontsize=9)
ax.legend(fontsize=8)
save(fig, "fig_4_33.png", A_FAMILY + B_FAMILY)

# --- Fig. 4.35: resistivity x fraction, re-solved on the saved final states --------------------
members = [m for m in B_FAMILY if finished(m)]
grid, solves, heat_seconds = heatmap.solve(
    [(m, emdem.latest_checkpoint(run_dir(m)), rows[m]["resistance_ohm_final"], m != "b0") for m in members], args.emdem,
    kept=lambda m, compute: emdem.derived(run_dir(m), rows[m]["kept"], "heatmap", compute))
os.makedirs(SWEEP, exist_ok=True)
heatmap.write_csv(os.path.join(SWEEP, "heatmap.csv"), grid, PERCENT)
if len(members) >= 2:
    fig_path = figure_path("fig_4_35.png", B_FAMILY)
    heatmap.figure(grid, members, PERCENT, fig_path, "Resistance by resistivity and fraction (cf. thesis Fig. 4.35)")


# --- Fig. 4.15 / 4.30: potential in the layer, unrolled side view of a quarter of the annulus ----
def side_view(ax, m, title):
    snaps = emdem.read_pvd(os.path.join(run_dir(m), "particles.pvd"))
    v = emdem.read_vtp(snaps[-1][1])
    x, y, z = v["points"].T
    theta = np.arctan2(y, x)
    keep = (theta > 0) & (theta < math.pi / 2) & (np.hypot(x, y) < 9e-3) & (np.hypot(x, y) > 5.25e-3)
    order = np.argsort(np.hypot(x, y)[keep])  # outer fragments drawn last (in front)
    arc = (theta * 7.29e-3)[keep][order] * 1e3
    conductive = (v["material"] != 0)[keep][order]  # material 0 is silica, the first of the case
    zz = z[keep][order] * 1e3
    pot = v["potential_V"][keep][order]
    sc = ax.scatter(arc[~conductive], zz[~conductive], c=pot[~conductive], s=4, cmap="jet", vmin=0, vmax=0.5)
    ax.scatter(arc[conductive], zz[conductive], c=pot[conductive], s=9, cmap="jet", vmin=0, vmax=0.5,
               edgecolors="k", linewidths=0.4)
    ax.set_title(title, fontsize=8)
    ax.set_xlim(0, 7.29 * math.pi / 2)
    ax.set_ylim(-0.02, 0.5)
    return sc


shown = [m for m in ("b0", "b1", "b3", "b6") if finished(m)]
if not all(os.path.exists(os.path.join(run_dir(m), "particles.pvd")) for m in shown):
    print("fig_4_30.png left as it is: the snapshots of " + ", ".join(shown) + " are not all in out/")
elif shown:
    fig, axes = plt.subplots(len(shown), 1, figsize=(10, 1.9 * len(shown) + 0.9), squeeze=False)
    fig.subplots_adjust(hspace=0.65)
    for ax, m in zip(axes[:, 0], shown):
        sc = side_view(ax, m, f"{m}: {PERCENT[m]} % Product D" if PERCENT[m] else "b0: silica alone")
        ax.set_ylabel("z [mm]", fontsize=8)
    axes[-1, 0].set_xlabel("arc length at 7.29 mm over a quarter of the annulus [mm]")
    cb = fig.colorbar(sc, ax=axes[:, 0].tolist(), shrink=0.8)
    cb.set_label("potential [V]")
    fig.suptitle("Potential in the layer at the end (cf. thesis Figs. 4.15, 4.30): rail at 0 V, wheel at 0.5 V; "
                 "ringed: Product D fragments; unconnected fragments at 0 V", fontsize=8)
    fig.savefig(figure_path("fig_4_30.png", ["b0", "b1", "b3", "b6"]), dpi=110)
    plt.close(fig)

# --- tables --------------------------------------------------------------------------------------
head = ["member", "mixture", "status", "particles", "first closed path [ms]", "final R [ohm]",
        "final R, solid-slab bound [ohm]", "conducting fragments (end)", "CoT (end)", "gap (end) [mm]",
        "run time [s]", "outputs (network, snapshots, checkpoints) [% of the run]"]
lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
def run_cells(m):
    total, outputs = emdem.read_run_log(run_dir(m))
    if total is None:
        return ["—", "—"]
    share = f"{100 * outputs / total:.1f}" if outputs is not None else "—"
    if emdem.run_log_resumed(run_dir(m)):  # the log times only the part after the resume
        return [f"resumed (last part {total:.0f})", share]
    return [f"{total:.0f}", share]


for m in B_FAMILY + A_FAMILY[1:] + ["b1-fine", "b4-fine"]:
    if m not in rows:
        continue
    r = rows[m]
    base = m.replace("-fine", "")
    mix = ("silica alone" if PERCENT[base] == 0 else
           f"{PERCENT[base]} % Product {'B' if base.startswith('a') else 'D'}") + (", finer fragments" if "fine" in m else "")
    if not finished(m):
        lines.append(f"| {m} | {mix} | {r['status']} |" + " |" * (len(head) - 3))
        continue
    s = series(m)
    closed = s["time_s"][s["open_circuit"] == 0]
    g = gap(m)
    # the resistance of a solid slab of the conductive (or silica) material filling the gap
    rho = RHO["silica"] if PERCENT[base] == 0 else RHO["conductive"]
    lines.append("| " + " | ".join([
        m, mix, "finished", f"{r['particles_final']:.0f}",
        f"{closed[0] * 1e3:.2f}" if len(closed) else "never",
        fmt_ohm(r["resistance_ohm_final"]), f"{rho * g / ANNULUS:.3g}", f"{r['conducting_particles_final']:.0f}",
        f"{r['cot_final']:.3f}", f"{g * 1e3:.3f}"] + run_cells(m)) + " |")
docs_blocks.generated(MD, "mixtures", "\n".join(lines))

if grid:
    docs_blocks.generated(MD, "heatmap", "\n".join(
        heatmap.table(grid, members, PERCENT, solves, heat_seconds, "tools/plot_hpt_electric.py", fmt_ohm)))

if single_lines:
    docs_blocks.generated(MD, "singles", "\n".join(
        f"- {lab}: final resistance {fmt_ohm(r)} ohm at Table 4.4's 4.31e-5 ohm m (re-solved on the last saved state)."
        for lab, r in single_lines))

# --- emdem beside the thesis: the numbers the explanations in the docs refer to --------------
def final(m):
    return rows[m]["resistance_ohm_final"] if finished(m) else None


lines = []
if finished("b0"):
    g = gap("b0")
    lines.append(f"- Silica alone (b0): emdem {fmt_ohm(final('b0'))} ohm; thesis about 58 kOhm. A solid silica slab "
                 f"filling the {g * 1e3:.2f} mm gap over the annulus has {fmt_ohm(RHO['silica'] * g / ANNULUS)} ohm.")
if finished("b6") and finished("b0"):
    lines.append(f"- Product D alone (b6) at 1e-6 ohm m: {fmt_ohm(final('b6'))} ohm, {final('b6') / (RHO['conductive'] * gap('b6') / ANNULUS):.1f} "
                 f"times its solid-slab bound; silica alone over Product D alone: {final('b0') / final('b6'):.2g} "
                 f"(the resistivities' ratio is {RHO['silica'] / RHO['conductive']:.2g}).")
if finished("b1") and finished("b0"):
    lines.append(f"- 5 % Product D (b1) cuts the resistance of the silica alone by a factor {final('b0') / final('b1'):.2g}; "
                 f"5 % Product B (a1) by {final('b0') / final('a1'):.2g}." if finished("a1") else "")
for m, f in (("b1", "b1-fine"), ("b4", "b4-fine")):
    if finished(m) and finished(f):
        lines.append(f"- Reduction check, {m}: fragments two thirds the size give {fmt_ohm(final(f))} ohm against "
                     f"{fmt_ohm(final(m))} ohm ({100 * (final(f) / final(m) - 1):+.0f} %).")
if grid:
    lines += heatmap.threshold_lines(grid, [m for m in B_FAMILY if finished(m) and m != "b0"], PERCENT, fmt_ohm)
docs_blocks.generated(MD, "comparison", "\n".join(x for x in lines if x))
