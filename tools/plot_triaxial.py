#!/usr/bin/python3
"""The figures and tables of docs/triaxial.md from the outputs of
    build/emdem sweep cases/triaxial/samples.toml     (out/samples/Iso, Ver, Hor)
    build/emdem sweep cases/triaxial/samples_30k.toml (30,000 spheres; with --sweep samples_30k)
Run
    /usr/bin/python3 tools/plot_triaxial.py [--sweep NAME] [--out OUT] [--docs DOCS] [--partial-to-docs]
Table 5.2's sample properties at p'0 (the last row before the shear), the drained responses
against axial strain (Figs. 5.5, 5.6, 5.8, 5.9, 5.11, 5.12), the rose diagrams of contact-normal
density coloured by the mean branch current (Fig. 5.10) and the normal-force chains (Fig. 5.7)
from the snapshots the runs write at the strains of those figures. Where a sample's run is
missing, Iso falls back to out/triaxial_iso (the shipped case), and any sample to the run kept in
RESULTS/SWEEP/NAME (emdem.kept): every run that has reached the end of its shear is kept there,
its series and the rose diagrams' data (emdem.derived), so that the docs can be regenerated,
and a sweep run over several checkouts drawn whole, without out/ (the force-chain figure needs
the run's snapshots and is left as it is for a kept run). Figures of a run that has not reached
the end of its shear go to OUT/SWEEP/partial/ unless --partial-to-docs. Another sweep than
samples (--sweep) writes its figures to DOCS/SWEEP/ and its tables to the blocks named
after it (samples-30k, shear-30k, roses-30k for samples_30k)."""
import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "python"))
import docs_blocks  # noqa: E402
import emdem  # noqa: E402
import emdem.fabric as fabric  # noqa: E402
import numpy as np  # noqa: E402
import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--sweep", default="samples", help="the sweep's out folder name (samples or samples_30k)")
ap.add_argument("--out", default="out")
ap.add_argument("--results", default="results", help="where finished runs are kept (emdem.kept)")
ap.add_argument("--docs", default="docs/triaxial")
ap.add_argument("--partial-to-docs", action="store_true")
args = ap.parse_args()
MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "triaxial.md")
DEFAULT = args.sweep == "samples"
SUFFIX = "" if DEFAULT else "-" + args.sweep.replace("samples_", "")  # the docs blocks' names: samples-30k
if not DEFAULT:
    args.docs = os.path.join(args.docs, args.sweep)
THESIS = {"Iso": (0.644, 4.69, 0.333, 0.333, -0.002), "Ver": (0.643, 4.68, 0.351, 0.324, 0.097),
          "Hor": (0.645, 4.69, 0.316, 0.342, -0.098)}  # Table 5.2: e0, CN0, Phi_v0, Phi_h0, a0
# each sample's run folders under OUT (the first that has a series) and the index of its shear stage
RUNS = [("Iso", (f"{args.sweep}/Iso",) + (("triaxial_iso",) if DEFAULT else ()), 2), ("Ver", (f"{args.sweep}/Ver",), 3),
        ("Hor", (f"{args.sweep}/Hor",), 3)]


def kept_folder(name):
    return os.path.join(args.results, args.sweep, name)


def run_folder(name, folders):
    """The sample's run: in OUT where it is there, else the kept one (None when neither)."""
    return emdem.first_run([os.path.join(args.out, f) for f in folders] + [kept_folder(name)])
END_STRAIN = 0.45
COLOURS = {"Iso": "tab:blue", "Ver": "tab:red", "Hor": "tab:green"}

def cell_text(rows):
    """The cell's lengths in the last row, in mm ('—' for runs written before the rig reported them)."""
    if "cell_x_m" not in rows.names:
        return "—"
    return " x ".join(f"{1e3 * rows[c][-1]:.1f}" for c in ("cell_x_m", "cell_y_m", "cell_z_m"))


table = ["| sample | source | e0 | CN0 | Phi_v0 | Phi_h0 | a0 | cell at p'0, x by y by z [mm] | axial strain reached | status |",
         "|---|---|---|---|---|---|---|---|---|---|"]
curves = []  # (name, shear rows, finished, run folder)
for name, folders, shear_stage in RUNS:
    t = THESIS[name]
    table.append(f"| {name} | thesis (Table 5.2) | {t[0]:.3f} | {t[1]:.2f} | {t[2]:.3f} | {t[3]:.3f} | {t[4]:.3f} | not given | 45 % | |")
    folder = run_folder(name, folders)
    if folder is None:
        table.append(f"| {name} | emdem | | | | | | | | not run |")
        continue
    s = emdem.read_series(os.path.join(folder, "series.csv"))
    shear = s.where(s["stage"] >= shear_stage)
    held = s.where(s["stage"] == shear_stage - 1)  # the sample at p'0: the last row before the shear
    if held.rows == 0:
        table.append(f"| {name} | emdem | | | | | | | | preparing |")
        continue
    done = shear.rows > 0 and shear["axial_strain"][-1] >= END_STRAIN * (1 - 1e-9)
    if done and folder != kept_folder(name):
        emdem.keep(folder, kept_folder(name), full_from_stage=shear_stage)
    reached = f"{100 * shear['axial_strain'][-1]:.1f} %" if shear.rows else "0 %"
    table.append(f"| {name} | emdem (p' = {held['p_Pa'][-1] / 1e3:.2f} kPa) | {held['void_ratio'][-1]:.3f} | "
                 f"{held['coordination_number'][-1]:.2f} | {held['phi_v'][-1]:.3f} | {held['phi_h'][-1]:.3f} | "
                 f"{held['anisotropy_a'][-1]:.3f} | {cell_text(held)} | {reached} | {'finished' if done else 'shearing'} |")
    if shear.rows > 0:
        curves.append((name, shear, done, folder))
docs_blocks.generated(MD, "samples" + SUFFIX, "\n".join(table))

# The fabric where Ver's and Hor's one-dimensional stage (to 1 kPa) ends, beside the same sample at p'0
prep = []
for name, folders, shear_stage in RUNS[1:]:
    folder = run_folder(name, folders)
    if folder is None:
        continue
    s = emdem.read_series(os.path.join(folder, "series.csv"))
    one_d, held = s.where(s["stage"] == 0), s.where(s["stage"] == shear_stage - 1)
    if one_d.rows == 0 or held.rows == 0:
        continue
    axes = "z reaches" if name == "Ver" else "x and y reach"
    stress = one_d["sigma_z_Pa"][-1] if name == "Ver" else 0.5 * (one_d["sigma_x_Pa"][-1] + one_d["sigma_y_Pa"][-1])
    prep.append(f"- {name}: where {axes} 1 kPa (the last row of the one-dimensional stage, {axes.split(' rea')[0]} at "
                f"{stress / 1e3:.2f} kPa): e {one_d['void_ratio'][-1]:.3f}, CN {one_d['coordination_number'][-1]:.2f}, "
                f"Phi_v {one_d['phi_v'][-1]:.3f}, Phi_h {one_d['phi_h'][-1]:.3f}, a {one_d['anisotropy_a'][-1]:.3f}; "
                f"at p'0 = 100 kPa: e {held['void_ratio'][-1]:.3f}, CN {held['coordination_number'][-1]:.2f}, "
                f"Phi_v {held['phi_v'][-1]:.3f}, Phi_h {held['phi_h'][-1]:.3f}, a {held['anisotropy_a'][-1]:.3f} "
                f"(Table 5.2: a0 {THESIS[name][4]:.3f}).")
# Ver's recompression loaded other ways from the state it began with (cases/triaxial/recompression.toml)
RECOMPRESSION = {"as-run": "as Ver ran it", "slow": "at a tenth of the largest strain rate",
                 "hold": "after 50 ms more at 1 kPa",
                 "equal-strain": "all three axes shortened at one rate to p' = 100 kPa, then each held there"}
recomp = emdem.sweep_members(args.out, args.results, "recompression", series=False) if DEFAULT else {}
if recomp:
    parts = []
    for m, how in RECOMPRESSION.items():
        if m in recomp and recomp[m]["status"] == "finished":
            r = recomp[m]
            parts.append(f"{how} ({m}): a {r['anisotropy_a_final']:.3f}, CN {r['coordination_number_final']:.2f}, "
                         f"e {r['void_ratio_final']:.3f}")
    if parts:
        prep.append("- Ver's recompression from the state it began with, at p'0 after 10 ms at 100 kPa "
                    "(`cases/triaxial/recompression.toml`): " + "; ".join(parts) + ".")
if prep:
    docs_blocks.generated(MD, "preparation" + SUFFIX, "\n".join(prep))

finished = bool(curves) and all(d for _, _, d, _ in curves) and len(curves) == len(RUNS)
SPHERES = f"{int(curves[0][1]['particles'][0]):,}" if curves else ""  # the figures' titles


def path_for(fname):
    return docs_blocks.figure_path(fname, finished, args.docs, os.path.join(args.out, args.sweep, "partial"),
                                   args.partial_to_docs)


def title(fig, which):
    fig.suptitle(f"Drained triaxial compression, {SPHERES} spheres (cf. thesis Fig. {which})", fontsize=9)
    fig.tight_layout()


LABELS = {"q_over_p": "q/p' (eq. 5.9)", "volumetric_strain": "volumetric strain (dilation > 0)",
          "coordination_number": "coordination number CN", "void_ratio": "void ratio e",
          "mean_contact_area_m2": "mean contact area A [m^2]", "anisotropy_a": "anisotropy a (eq. 5.8)",
          "a_times_A": "a x A [m^2]", "resistance_ohm": "bulk resistance [ohm]", "axial_strain": "axial strain [%]",
          "bulk_resistivity_ohm_m": "bulk resistivity R Lx Ly / Lz [ohm m]"}


def plot_against(fname, which, pairs):
    """Panels of y against x (x 'axial_strain' in percent), every sample on each."""
    fig, axes = plt.subplots(1, len(pairs), figsize=(4.4 * len(pairs), 3.7), squeeze=False)
    for ax, (xcol, ycol, small) in zip(axes[0], pairs):
        for name, sh, _, _ in curves:
            x = 100 * sh[xcol] if xcol == "axial_strain" else sh[xcol]
            y = 100 * sh[ycol] if ycol == "axial_strain" else sh[ycol]
            keep = x <= small if small else np.ones(len(x), bool)
            ax.plot(x[keep], y[keep], color=COLOURS[name], label=name, lw=1.2)
        ax.set_xlabel(LABELS[xcol] + (f" (to {small:g} %)" if small else ""))
        ax.set_ylabel(LABELS[ycol])
        for col, setter in ((xcol, ax.set_xscale), (ycol, ax.set_yscale)):
            if col in ("resistance_ohm", "bulk_resistivity_ohm_m"):
                setter("log")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="best")
    title(fig, which)
    fig.savefig(path_for(fname), dpi=110)
    plt.close(fig)


def snapshots(folder):
    """The run's snapshots at chosen strains: [(strain asked, strain at the row, step)]."""
    path = os.path.join(folder, "snapshots_at.csv")
    if not os.path.exists(path):
        return []
    at = emdem.read_series(path)
    return [(at["value"][k], at["axial_strain"][k], int(at["step"][k])) for k in range(at.rows)]


def rose_data(name, folder, done):
    """[(strain asked, strain at the row, sector centres, contact-normal density, mean branch
    current)] at each snapshot of the run, from its contact and branch snapshots (kept with a
    finished run, emdem.derived, for when the snapshots are gone)."""
    def compute():
        data = []
        for asked, got, step in snapshots(folder):
            if not os.path.exists(os.path.join(folder, f"branches_{step:09d}.vtp")):
                continue
            contacts = emdem.read_vtp(os.path.join(folder, f"contacts_{step:09d}.vtp"))
            branches = emdem.read_vtp(os.path.join(folder, f"branches_{step:09d}.vtp"))
            centres, density, _ = fabric.rose(fabric.branch_directions(contacts))
            _, _, current = fabric.rose(fabric.branch_directions(branches), values=np.abs(branches["current_A"]))
            data.append([float(asked), float(got), centres.tolist(), density.tolist(), current.tolist()])
        return data
    data = emdem.derived(folder, kept_folder(name) if done else None, "roses", compute) or []
    return [(asked, got, *map(np.asarray, arrays)) for asked, got, *arrays in data]


def rose_figure(name, folder, done):
    data = rose_data(name, folder, done)
    if not data:
        return None
    cols = 5
    rows = (len(data) + cols - 1) // cols
    fig = plt.figure(figsize=(3.0 * cols, 3.1 * rows + 0.6))
    hi = max(np.nanmax(c) for *_, c in data)
    norm = matplotlib.colors.Normalize(vmin=0, vmax=hi)
    cmap = plt.get_cmap("viridis")
    rmax = max(d.max() for _, _, _, d, _ in data)
    width = 2 * np.pi / len(data[0][2])
    for k, (asked, got, centres, density, current) in enumerate(data):
        ax = fig.add_subplot(rows, cols, k + 1, projection="polar")
        ax.bar(centres, density, width=width, color=cmap(norm(np.nan_to_num(current))), edgecolor="k", lw=0.3)
        ax.set_ylim(0, rmax * 1.05)
        ax.set_yticklabels([])
        ax.set_xticks(np.radians([0, 45, 90, 135, 180, 225, 270, 315]))
        ax.tick_params(labelsize=6)
        ax.set_title(f"axial strain {100 * got:.2f} %", fontsize=8)
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=fig.axes, shrink=0.6, label="mean branch current [A]")
    fig.suptitle(f"{name}: contact-normal density in vertical planes (bar length, 1/rad; 90 deg vertical), "
                 f"coloured by the mean branch current (cf. thesis Fig. 5.10)", fontsize=9)
    fname = f"fig_5_10_{name.lower()}.png"
    fig.savefig(path_for(fname), dpi=100)
    plt.close(fig)
    return fname, data


def chains_figure(name, folder, strains=(0, 0.01, 0.05, 0.11)):
    """Normal-force chains in a vertical slab through the middle of the cell (Fig. 5.7)."""
    snaps = {round(a, 6): (g, st) for a, g, st in snapshots(folder)
             if os.path.exists(os.path.join(folder, f"contacts_{st:09d}.vtp"))}
    chosen = [(s, snaps[round(s, 6)]) for s in strains if round(s, 6) in snaps]
    if not chosen:
        return None
    fig, axes = plt.subplots(1, len(chosen), figsize=(3.4 * len(chosen), 3.8), squeeze=False)
    for ax, (_, (got, step)) in zip(axes[0], chosen):
        c = emdem.read_vtp(os.path.join(folder, f"contacts_{step:09d}.vtp"))
        p = np.asarray(c["points"], dtype=float)
        a, b = p[c["lines"][:, 0]], p[c["lines"][:, 1]]
        fn = np.asarray(c["normal_force_N"], dtype=float)
        y0 = 0.5 * (p[:, 1].min() + p[:, 1].max())
        slab = np.abs(0.5 * (a[:, 1] + b[:, 1]) - y0) < 2.5e-3  # about one grain either side
        mean = fn.mean()
        segs = np.stack([a[slab][:, [0, 2]], b[slab][:, [0, 2]]], axis=1) * 1e3
        lc = LineCollection(segs, linewidths=0.3 + 1.2 * fn[slab] / mean, cmap="inferno_r",
                            norm=matplotlib.colors.Normalize(0, 4 * mean))
        lc.set_array(fn[slab])
        ax.add_collection(lc)
        ax.set_aspect("equal")
        ax.autoscale()
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("z [mm]")
        ax.set_title(f"axial strain {100 * got:.2f} %", fontsize=8)
    fig.suptitle(f"{name}: contact normal forces in a 5 mm slab at mid-y (width and colour: the force; cf. thesis Fig. 5.7)",
                 fontsize=9)
    fig.tight_layout()
    fig.colorbar(lc, ax=list(axes[0]), shrink=0.8, label="normal force [N]")
    fname = f"fig_5_7_{name.lower()}.png"
    fig.savefig(path_for(fname), dpi=110)
    plt.close(fig)
    return fname


def resistivity_text(sh, k11):
    """The bulk resistivity at the start, at 11 % and at the end, for the shear block ('' for older runs)."""
    if "bulk_resistivity_ohm_m" not in sh.names:
        return ""
    rho = sh["bulk_resistivity_ohm_m"]
    return (f"bulk resistivity {rho[0]:.2e} ohm m at the start, {rho[min(k11, sh.rows - 1)]:.2e} at 11 %, "
            f"{rho[-1]:.2e} at the end; ")


if curves:
    plot_against("fig_5_5.png", "5.5", [("axial_strain", "q_over_p", None), ("axial_strain", "q_over_p", 2),
                                        ("axial_strain", "volumetric_strain", None), ("axial_strain", "volumetric_strain", 2)])
    plot_against("fig_5_6.png", "5.6", [("axial_strain", "coordination_number", None), ("axial_strain", "void_ratio", None),
                                        ("axial_strain", "mean_contact_area_m2", None)])
    plot_against("fig_5_8.png", "5.8", [("axial_strain", "resistance_ohm", None), ("axial_strain", "resistance_ohm", 2),
                                        ("resistance_ohm", "q_over_p", None), ("resistance_ohm", "volumetric_strain", None)])
    if all("bulk_resistivity_ohm_m" in sh.names for _, sh, _, _ in curves):
        plot_against("fig_5_8_resistivity.png", "5.8, the cell's shape taken out",
                     [("axial_strain", "bulk_resistivity_ohm_m", None), ("axial_strain", "bulk_resistivity_ohm_m", 2)])
    plot_against("fig_5_9.png", "5.9", [("resistance_ohm", "coordination_number", None), ("resistance_ohm", "void_ratio", None),
                                        ("resistance_ohm", "mean_contact_area_m2", None)])
    plot_against("fig_5_11.png", "5.11", [("axial_strain", "anisotropy_a", None), ("q_over_p", "anisotropy_a", None),
                                          ("resistance_ohm", "anisotropy_a", None)])
    plot_against("fig_5_12.png", "5.12", [("axial_strain", "a_times_A", None), ("q_over_p", "a_times_A", None),
                                          ("resistance_ohm", "a_times_A", None)])
    lines = []
    for name, sh, _, folder in curves:
        ea = sh["axial_strain"]
        k11 = int(np.searchsorted(ea, 0.11))
        peak = int(np.argmax(sh["q_over_p"]))
        lines.append(
            f"- {name}: q/p' {sh['q_over_p'][peak]:.3f} at most (at {100 * ea[peak]:.1f} %), {sh['q_over_p'][-1]:.3f} at "
            f"{100 * ea[-1]:.1f} %; volumetric strain {sh['volumetric_strain'][min(k11, sh.rows - 1)]:+.4f} at 11 % and "
            f"{sh['volumetric_strain'][-1]:+.4f} at the end; a {sh['anisotropy_a'][0]:.3f} at the start, "
            f"{sh['anisotropy_a'][min(k11, sh.rows - 1)]:.3f} at 11 %, {sh['anisotropy_a'][-1]:.3f} at the end; bulk resistance "
            f"{sh['resistance_ohm'][0]:.2e} ohm at the start, {sh['resistance_ohm'][min(k11, sh.rows - 1)]:.2e} at 11 %, "
            f"{sh['resistance_ohm'][-1]:.2e} at the end; {resistivity_text(sh, k11)}largest inertial number {sh['inertial_number'].max():.2g}, largest "
            f"unbalanced-force ratio {sh['unbalanced_force_ratio'].max():.2g}; lateral stress "
            f"{(0.5 * (sh['sigma_x_Pa'] + sh['sigma_y_Pa'])).mean() / 1e3:.2f} kPa on average (held at 100 kPa).")
    if len(curves) > 1:
        ends = [sh for _, sh, d, _ in curves if d]
        if len(ends) == len(curves):
            q = [sh["q_over_p"][-1] for sh in ends]
            r = [sh["resistance_ohm"][-1] for sh in ends]
            line = (f"- At 45 %: q/p' spans {min(q):.3f}-{max(q):.3f} ({100 * (max(q) - min(q)) / np.mean(q):.1f} % of the mean), "
                    f"bulk resistance {min(r):.2e}-{max(r):.2e} ohm (a factor {max(r) / min(r):.2f})")
            if all("bulk_resistivity_ohm_m" in sh.names for sh in ends):
                rho = [sh["bulk_resistivity_ohm_m"][-1] for sh in ends]
                rho0 = [sh["bulk_resistivity_ohm_m"][0] for sh in ends]
                line += (f", bulk resistivity {min(rho):.2e}-{max(rho):.2e} ohm m (a factor {max(rho) / min(rho):.2f}; "
                         f"at the start of the shear a factor {max(rho0) / min(rho0):.2f})")
            lines.append(line + ".")
            by_name = {name: sh for name, sh, _, _ in curves}
            if "Iso" in by_name and all("cell_x_m" in sh.names for sh in ends):
                def shape(sh, k):
                    """Lz / (Lx Ly) of row k: the resistance of a cell of unit resistivity between its z faces."""
                    return sh["cell_z_m"][k] / (sh["cell_x_m"][k] * sh["cell_y_m"][k])
                iso = by_name["Iso"]
                parts = [f"{n} {shape(sh, 0) / shape(iso, 0):.2f} at the start and {shape(sh, -1) / shape(iso, -1):.2f} at 45 % "
                         f"(resistance {sh['resistance_ohm'][0] / iso['resistance_ohm'][0]:.2f} and "
                         f"{sh['resistance_ohm'][-1] / iso['resistance_ohm'][-1]:.2f})" for n, sh in by_name.items() if n != "Iso"]
                lines.append("- The cell's shape factor Lz / (Lx Ly), relative to Iso's, with the bulk resistance relative "
                             "to Iso's beside it: " + "; ".join(parts) + ".")
    docs_blocks.generated(MD, "shear" + SUFFIX, "\n".join(lines))
    roses = []
    for name, _, done, folder in curves:
        got = rose_figure(name, folder, done)
        if got:
            fname, data = got
            # the share of contact normals within 45 deg of the vertical, and the current there
            # over the current in the horizontal sectors, at each strain
            row = []
            for asked, strain, centres, density, current in data:
                deg = np.degrees(centres) % 180
                vert = (deg >= 45) & (deg < 135)
                share = density[vert].sum() / density.sum()
                ratio = np.nanmean(current[vert]) / np.nanmean(current[~vert])
                row.append(f"{100 * strain:.2f} %: {100 * share:.1f} % / {ratio:.2f}")
            link = os.path.relpath(os.path.join(args.docs, fname), os.path.dirname(MD))
            roses.append(f"- {name} ([figure]({link})): " + "; ".join(row))
        chains_figure(name, folder)
    if roses:
        docs_blocks.generated(MD, "roses" + SUFFIX, "At each strain: the share of contact normals within 45 degrees of the vertical "
                              "(isotropic: 50 %) / the mean branch current in those sectors over that in the others.\n\n"
                              + "\n".join(roses))

# The speed-up check: Iso sheared at 1 /s (cases/triaxial/rate_check.toml) beside 0.5 /s.
rate = emdem.sweep_members(args.out, args.results, "rate_check", full_from_stage=2).get("Iso-1") if DEFAULT else None
iso = next((c for c in curves if c[0] == "Iso"), None)
if iso and rate and emdem.has_series(rate["folder"]):
    f = emdem.read_series(os.path.join(rate["folder"], "series.csv"))
    fast = f.where(f["stage"] >= 2)
    slow = iso[1]
    if fast.rows > 1:
        top = min(fast["axial_strain"][-1], slow["axial_strain"][-1])
        fig, axes = plt.subplots(1, 3, figsize=(13, 3.7))
        for ax, col in zip(axes, ("q_over_p", "volumetric_strain", "resistance_ohm")):
            ax.plot(100 * slow["axial_strain"], slow[col], label="0.5 /s (the cases)", lw=1.0)
            ax.plot(100 * fast["axial_strain"], fast[col], label="1 /s", lw=1.0, ls="--")
            ax.set_xlabel(LABELS["axial_strain"])
            ax.set_ylabel(LABELS[col])
            if col == "resistance_ohm":
                ax.set_yscale("log")
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=8)
        title(fig, "5.5 and 5.8, Iso at two axial strain rates")
        fig.savefig(path_for("rate_check.png") if fast["axial_strain"][-1] >= END_STRAIN * (1 - 1e-9) or args.partial_to_docs
                    else os.path.join(args.out, "rate_check", "rate_check.png"), dpi=110)
        plt.close(fig)
        grid = np.linspace(0.01, top, 200)

        def mean_rel(col, log=False):
            a = np.interp(grid, slow["axial_strain"], slow[col])
            b = np.interp(grid, fast["axial_strain"], fast[col])
            return np.mean(np.abs(np.log(b / a))) if log else np.mean(np.abs(b - a) / np.abs(a))

        lines = [f"From 1 % to {100 * top:.1f} % axial strain, 1 /s against 0.5 /s: q/p' differs by "
                 f"{100 * mean_rel('q_over_p'):.1f} % on average, the bulk resistance by a factor "
                 f"{math.exp(mean_rel('resistance_ohm', log=True)):.2f} on average (geometric); the largest inertial number "
                 f"{fast['inertial_number'].max():.2g} at 1 /s and {slow['inertial_number'].max():.2g} at 0.5 /s."]
        for s_ in (0.05, 0.1, 0.2, 0.3, 0.45):
            if s_ <= top + 1e-9:
                lines.append(f"- at {100 * s_:g} %: q/p' {np.interp(s_, slow['axial_strain'], slow['q_over_p']):.3f} (0.5 /s) and "
                             f"{np.interp(s_, fast['axial_strain'], fast['q_over_p']):.3f} (1 /s); bulk resistance "
                             f"{np.interp(s_, slow['axial_strain'], slow['resistance_ohm']):.3g} and "
                             f"{np.interp(s_, fast['axial_strain'], fast['resistance_ohm']):.3g} ohm")
        docs_blocks.generated(MD, "rate", "\n".join(lines))
