"""Thesis Fig. 4.35 and its table: the wheel-rail resistance of Product D mixtures re-solved on their
saved final states for the resistivities of Table 4.7 and beyond. The electrical model does not act
on the mechanics, so one mechanical run per fraction serves every resistivity; used by
tools/plot_hpt_electric.py (the reduced mixtures) and tools/plot_electroactivity.py (full size)."""
import math
import os
import time

import emdem
import matplotlib.pyplot as plt
import numpy as np

TABLE_4_7 = [4.31e-5, 5e-6, 1e-6, 1e-7, 1.66e-8]  # ohm m, Product D
# beyond Table 4.7, up to where emdem's 10 ohm contour lies
EXTENDED = [1e-4, 1e-3, 1e-2, 1e-1, 1.0]
RESISTIVITIES = sorted(TABLE_4_7 + EXTENDED)


def solve(members, binary=None, kept=None):
    """The grid {(name, resistivity): resistance_ohm}, the number of network solves and the seconds
    they took, for members [(name, final checkpoint, resistance of the run, holds Product D)]; a member
    without Product D (the silica alone) keeps the run's own resistance at every resistivity. Where
    kept(name, compute) is given, each member's solves go through it (emdem.derived with the
    member's kept run: a kept run's resistances, solves and seconds, with no checkpoint)."""
    grid, solves, seconds = {}, 0, 0.0
    for name, ckpt, run_r, has_d in members:
        def compute():
            t0 = time.monotonic()
            rs = [emdem.network(ckpt, {"productD": rho}, binary)[1] if has_d else run_r for rho in RESISTIVITIES]
            return {"resistance_ohm": rs, "solves": len(rs) if has_d else 0, "seconds": time.monotonic() - t0}
        got = kept(name, compute) if kept else compute()
        grid.update(zip([(name, rho) for rho in RESISTIVITIES], got["resistance_ohm"]))
        solves += got["solves"]
        seconds += got["seconds"]
    return grid, solves, seconds


def write_csv(path, grid, percent):
    """The grid as CSV (member, percent_productD, resistivity_ohm_m, resistance_ohm), written atomically."""
    with open(path + ".tmp", "w") as f:
        f.write("member,percent_productD,resistivity_ohm_m,resistance_ohm\n")
        for (m, rho), r in sorted(grid.items(), key=lambda kv: (percent[kv[0][0]], kv[0][1])):
            f.write(f"{m},{percent[m]},{rho:.6g},{r:.9g}\n")
    os.replace(path + ".tmp", path)


def figure(grid, names, percent, path, title):
    """log10 R over fraction and resistivity with the 10 ohm contour; needs two fractions or more."""
    xs = [percent[m] for m in names]
    z = np.array([[math.log10(grid[(m, rho)]) for m in names] for rho in RESISTIVITIES])
    fig, ax = plt.subplots(figsize=(7, 4.6))
    mesh = ax.pcolormesh(xs, RESISTIVITIES, z, shading="gouraud", cmap="viridis")
    cb = fig.colorbar(mesh, ax=ax)
    cb.set_label("log10 resistance [ohm]")
    if z.min() < 1 < z.max():
        cs = ax.contour(xs, RESISTIVITIES, z, levels=[1.0], colors="w", linewidths=1.5)
        ax.clabel(cs, fmt={1.0: "10 ohm"}, fontsize=8)
    ax.plot(np.repeat(xs, len(TABLE_4_7)), np.tile(TABLE_4_7, len(xs)), "k.", ms=4, label="Table 4.7")
    ax.plot(np.repeat(xs, len(EXTENDED)), np.tile(EXTENDED, len(xs)), "kx", ms=3, label="beyond Table 4.7")
    ax.legend(fontsize=7, loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, frameon=False)
    ax.set_yscale("log")
    ax.set_xlabel("Product D [% of the volume]")
    ax.set_ylabel("Product D resistivity [ohm m]")
    ax.set_title(title, fontsize=9, loc="left", pad=14)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def table(grid, names, percent, solves, seconds, tool, fmt):
    """The grid as a markdown table, resistivities down and fractions across, and how long it took."""
    out = ["| Product D resistivity [ohm m] | " + " | ".join(f"{percent[m]} %" for m in names) + " |",
           "|---|" + "---|" * len(names)]
    for rho in RESISTIVITIES:
        out.append(f"| {rho:.3g}{'' if rho in TABLE_4_7 else ' (beyond Table 4.7)'} | "
                   + " | ".join(fmt(grid[(m, rho)]) for m in names) + " |")
    out.append(f"\nResistance in ohm; {solves} network solves on the saved final states in {seconds:.1f} s "
               f"(`{tool}`, one `emdem network` process per solve).")
    return out


def rho_text(rho):
    """A resistivity as the text writes it: 4.31e-5, 1e-2."""
    mant, exp = f"{rho:.2e}".split("e")
    return f"{mant.rstrip('0').rstrip('.')}e{int(exp)}"


def threshold_lines(grid, members, percent, fmt):
    """Where the 10 ohm of a track circuit falls in the grid, for the members holding Product D: the
    largest resistance at Table 4.7's resistivities (the largest resistivity, the resistance rising
    with it), and the resistivities between which the smallest fraction crosses 10 ohm."""
    top = max(TABLE_4_7)
    worst = max(members, key=lambda m: grid[(m, top)])
    r = grid[(worst, top)]
    out = [f"- Every Product D mixture of Table 4.6 at every resistivity of Table 4.7 stays below {fmt(r)} ohm "
           f"(the largest: {percent[worst]} % at {rho_text(top)} ohm m){', far below 10 ohm' if r < 1 else ''}."]
    least = min(members, key=lambda m: percent[m])
    below = [rho for rho in RESISTIVITIES if grid[(least, rho)] < 10]
    above = [rho for rho in RESISTIVITIES if grid[(least, rho)] >= 10]
    if below and above:
        a, b = max(below), min(above)
        out.append(f"- In emdem the 10 ohm contour lies between 0 and {percent[least]} % Product D below about "
                   f"{rho_text(a)} ohm m: {percent[least]} % reaches {fmt(grid[(least, a)])} ohm at {rho_text(a)} ohm m "
                   f"and {fmt(grid[(least, b)])} ohm at {rho_text(b)} ohm m.")
    return out
