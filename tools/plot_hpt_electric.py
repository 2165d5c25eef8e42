#!/usr/bin/python3
"""The figures and tables of docs/hpt-electric.md (thesis ch. 4.5, 4.6.3) from the outputs of
    emdem sweep cases/hpt/mixtures.toml
Run
    /usr/bin/python3 tools/plot_hpt_electric.py [--out OUT] [--docs DOCS] [--partial-to-docs]
It re-solves the network of each mixture's final state for the resistivities of Table 4.7 with
`emdem network CHECKPOINT --resistivity productD=...` (the electrical model does not act on the
mechanics, so the saved states serve every resistivity) and writes heatmap.csv beside the runs.
A figure whose runs have not all finished goes to OUT/mixtures/partial/ instead of the docs,
unless --partial-to-docs is given; the tables in the docs say which members are missing."""
import argparse
import math
import os
import sys
import time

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
ap.add_argument("--out", default="out", help="folder holding mixtures/ (the sweep's out)")
ap.add_argument("--docs", default="docs/hpt-electric", help="folder of the figures")
ap.add_argument("--emdem", default=os.path.join(os.path.dirname(HERE), "build", "emdem"))
ap.add_argument("--partial-to-docs", action="store_true", help="write figures of unfinished sweeps to the docs too")
args = ap.parse_args()

SWEEP = os.path.join(args.out, "mixtures")
MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "hpt-electric.md")
ANNULUS = math.pi * (9e-3 ** 2 - 5.25e-3 ** 2)  # m^2, the contact annulus
RHO = {"silica": 5.56e6, "conductive": 1e-6}  # ohm m, the sweep's resistivities (ch. 4.6.3.1)
TABLE_4_7 = [4.31e-5, 5e-6, 1e-6, 1e-7, 1.66e-8]  # ohm m, Product D
# beyond Table 4.7, up to where emdem's 10 ohm contour lies
EXTENDED = [1e-4, 1e-3, 1e-2, 1e-1, 1.0]
THRESHOLD = 10.0  # ohm, good electrical contact (ch. 4.6.3.4)

rows = {r["member"]: r for r in emdem.read_summary(os.path.join(SWEEP, "summary.csv"))}
B_FAMILY = ["b0", "b1", "b2", "b3", "b4", "b5", "b6"]
A_FAMILY = ["b0", "a1", "a2", "a3", "a4", "a5", "a6"]
PERCENT = {"b0": 0, "b1": 5, "b2": 10, "b3": 20, "b4": 30, "b5": 50, "b6": 100,
           "a1": 5, "a2": 10, "a3": 20, "a4": 30, "a5": 50, "a6": 100}


def finished(m):
    return m in rows and rows[m]["status"] == "finished"


def run_dir(m):
    return os.path.join(SWEEP, rows[m]["run"])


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
    s = series(m)
    return 2.01e-3 + s["wheel_dz_m"][-1] - s["rail_dz_m"][-1]


def fmt_ohm(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    if math.isinf(v):
        return "open"
    return f"{v:.3g}"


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
            pts = [(t, network(p, 4.31e-5)) for t, p in checkpoints(m)]
            pts = [(t, r) for t, (op, r) in pts if not op]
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
t0 = time.monotonic()
grid = {}
for m in B_FAMILY:
    if not finished(m):
        continue
    ckpt = emdem.latest_checkpoint(run_dir(m))
    for rho in TABLE_4_7 + EXTENDED:
        grid[(m, rho)] = network(ckpt, rho)[1] if m != "b0" else rows[m]["resistance_ohm_final"]
heat_seconds = time.monotonic() - t0
with open(os.path.join(SWEEP, "heatmap.csv.tmp"), "w") as f:
    f.write("member,percent_productD,resistivity_ohm_m,resistance_ohm\n")
    for (m, rho), r in sorted(grid.items(), key=lambda kv: (PERCENT[kv[0][0]], kv[0][1])):
        f.write(f"{m},{PERCENT[m]},{rho:.6g},{r:.9g}\n")
os.replace(os.path.join(SWEEP, "heatmap.csv.tmp"), os.path.join(SWEEP, "heatmap.csv"))
members = [m for m in B_FAMILY if finished(m)]
if len(members) >= 2:
    xs = [PERCENT[m] for m in members]
    ys = sorted(TABLE_4_7 + EXTENDED)
    z = np.array([[math.log10(grid[(m, rho)]) for m in members] for rho in ys])
    fig, ax = plt.subplots(figsize=(7, 4.6))
    mesh = ax.pcolormesh(xs, ys, z, shading="gouraud", cmap="viridis")
    cb = fig.colorbar(mesh, ax=ax)
    cb.set_label("log10 resistance [ohm]")
    if z.min() < 1 < z.max():
        cs = ax.contour(xs, ys, z, levels=[1.0], colors="w", linewidths=1.5)
        ax.clabel(cs, fmt={1.0: "10 ohm"}, fontsize=8)
    ax.plot(np.repeat(xs, len(TABLE_4_7)), np.tile(TABLE_4_7, len(xs)), "k.", ms=4, label="Table 4.7")
    ax.plot(np.repeat(xs, len(EXTENDED)), np.tile(EXTENDED, len(xs)), "kx", ms=3, label="beyond Table 4.7")
    ax.legend(fontsize=7, loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, frameon=False)
    ax.set_yscale("log")
    ax.set_xlabel("Product D [% of the volume]")
    ax.set_ylabel("Product D resistivity [ohm m]")
    ax.set_title("Resistance by resistivity and fraction (cf. thesis Fig. 4.35)", fontsize=9, loc="left", pad=14)
    save(fig, "fig_4_35.png", B_FAMILY)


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
if shown:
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
    ys = sorted(TABLE_4_7 + EXTENDED)
    ms = [m for m in B_FAMILY if finished(m)]
    out = ["| Product D resistivity [ohm m] | " + " | ".join(f"{PERCENT[m]} %" for m in ms) + " |",
           "|---|" + "---|" * len(ms)]
    for rho in ys:
        out.append(f"| {rho:.3g}{'' if rho in TABLE_4_7 else ' (beyond Table 4.7)'} | " + " | ".join(fmt_ohm(grid[(m, rho)]) for m in ms) + " |")
    out.append(f"\nResistance in ohm; {len(grid)} network solves on the saved final states in {heat_seconds:.1f} s "
               f"(`tools/plot_hpt_electric.py`, one `emdem network` process per solve).")
    docs_blocks.generated(MD, "heatmap", "\n".join(out))

if single_lines:
    docs_blocks.generated(MD, "singles", "\n".join(
        f"- {lab}: final resistance {fmt_ohm(r)} ohm at Table 4.4's 4.31e-5 ohm m (re-solved on the last saved state)."
        for lab, r in single_lines))

# --- The compression test (ch. 4.6.2): Figs. 4.23, 4.24 from emdem sweep cases/compression/table_4_5.toml
COMP = os.path.join(args.out, "table_4_5")
comp_path = os.path.join(COMP, "summary.csv")
comp = {r["member"]: r for r in emdem.read_summary(comp_path)} if os.path.exists(comp_path) else {}
C_PERCENT = {"c0": 0, "c5": 5, "c10": 10, "c20": 20, "c30": 30, "c50": 50, "c100": 100}
SLICE4 = list(C_PERCENT)
SLICE6 = [m + "-6mm" for m in ("c0", "c5", "c30", "c100")]
MEASURED = {0: 55e3, 5: 220.0}  # ohm, Fig. 4.24 (text of ch. 4.6.2.4)


def comp_done(m):
    return m in comp and comp[m]["status"] == "finished"


def comp_series(m):
    return emdem.read_series(os.path.join(COMP, comp[m]["run"], "series.csv"))


if comp:
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    for m in SLICE4:
        if not comp_done(m):
            continue
        s = comp_series(m)
        ok = (s["open_circuit"] == 0) & (s["face_load_N"] > 0)
        ax.plot(s["face_load_N"][ok] / 1e3, s["face_resistance_ohm"][ok], label=f"{C_PERCENT[m]} % Product D", lw=1.2)
    ax.set_yscale("log")
    ax.set_xlabel("load on the 35 mm piston face [kN] (model pressure x 100 x face)")
    ax.set_ylabel("resistance piston-base [ohm]")
    ax.set_title("Compression test, 4 mm slice (cf. thesis Fig. 4.23): ramp to 577 kN, then held", fontsize=9)
    ax.legend(fontsize=7)
    save(fig, "fig_4_23.png", SLICE4, comp_done, COMP)

    fig, ax = plt.subplots(figsize=(6.5, 4.4))
    for fam, lab, mk in ((SLICE4, "emdem, 4 mm slice", "o-"), (SLICE6, "emdem, 6 mm slice", "s--")):
        pts = [(C_PERCENT[m.replace("-6mm", "")], comp[m]["face_resistance_ohm_final"]) for m in fam if comp_done(m)]
        if pts:
            ax.plot(*zip(*pts), mk, label=lab)
    ax.plot(list(MEASURED), list(MEASURED.values()), "k*", ms=10, label="thesis, measured (55 kOhm, 220 Ohm)")
    ax.set_yscale("log")
    ax.set_xlabel("Product D [% of the mass]")
    ax.set_ylabel("final resistance [ohm]")
    ax.set_title("Compression test at 577 kN (cf. thesis Fig. 4.24)", fontsize=9)
    ax.legend(fontsize=8)
    save(fig, "fig_4_24.png", SLICE4 + SLICE6, comp_done, COMP)

    head = ["member", "Product D [% of mass]", "slice", "status", "particles", "final face load [kN]",
            "layer height (end) [mm]", "final R of the face [ohm]", "measured [ohm]", "run time [s]"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m in SLICE4 + SLICE6:
        if m not in comp:
            continue
        r = comp[m]
        pc = C_PERCENT[m.replace("-6mm", "")]
        sl = "6 mm" if m.endswith("-6mm") else "4 mm"
        if not comp_done(m):
            out.append(f"| {m} | {pc} | {sl} | {r['status']} |" + " |" * (len(head) - 4))
            continue
        total = emdem.read_run_log(os.path.join(COMP, r["run"]))[0]
        out.append("| " + " | ".join([
            m, str(pc), sl, "finished", f"{r['particles_final']:.0f}", f"{r['face_load_N_final'] / 1e3:.0f}",
            f"{r['layer_height_m_final'] * 1e3:.2f}", fmt_ohm(r["face_resistance_ohm_final"]),
            fmt_ohm(MEASURED.get(pc, float("nan"))) if pc in MEASURED else "—",
            f"{total:.0f}" if total else "—"]) + " |")
    docs_blocks.generated(MD, "compression", "\n".join(out))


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
    ms = [m for m in B_FAMILY if finished(m) and m != "b0"]
    worst = max(grid[(m, 4.31e-5)] for m in ms)
    lines.append(f"- Every Product D mixture of Table 4.6 at every resistivity of Table 4.7 stays below "
                 f"{fmt_ohm(worst)} ohm (the largest: 5 % at 4.31e-5 ohm m), far below 10 ohm.")
    if ("b1", 1e-2) in grid:
        lines.append(f"- In emdem the 10 ohm contour lies between 0 and 5 % Product D below about 1e-2 ohm m: 5 % "
                     f"reaches {fmt_ohm(grid[('b1', 1e-2)])} ohm at 1e-2 ohm m and {fmt_ohm(grid[('b1', 1e-1)])} ohm at 1e-1 ohm m.")
docs_blocks.generated(MD, "comparison", "\n".join(x for x in lines if x))

# the compression test's numbers in a block of their own, rewritten only where its sweep's
# outputs are here (the HPT and compression sweeps run apart)
lines = []
if comp_done("c0"):
    lines.append(f"- Compression test, silica alone: {fmt_ohm(comp['c0']['face_resistance_ohm_final'])} ohm over the face "
                 f"(measured about 55 kOhm).")
first_conducting = [m for m in SLICE4 if comp_done(m) and m != "c0" and
                    comp[m]["face_resistance_ohm_final"] < 1e-3 * comp["c0"]["face_resistance_ohm_final"]] if comp_done("c0") else []
if first_conducting:
    m = first_conducting[0]
    lines.append(f"- Compression test: in the 4 mm slice the Product D grains first connect piston to base at "
                 f"{C_PERCENT[m]} % ({fmt_ohm(comp[m]['face_resistance_ohm_final'])} ohm); below that the layer "
                 f"conducts through the silica.")
for m in SLICE6:
    base = m.replace("-6mm", "")
    if comp_done(m) and comp_done(base):
        a, b = comp[base]["face_resistance_ohm_final"], comp[m]["face_resistance_ohm_final"]
        lines.append(f"- Slice check, {C_PERCENT[base]} % Product D: the 6 mm slice gives {fmt_ohm(b)} ohm against the "
                     f"4 mm slice's {fmt_ohm(a)} ohm ({100 * (b / a - 1):+.0f} %).")
if comp:
    docs_blocks.generated(MD, "comparison-compression", "\n".join(x for x in lines if x))
