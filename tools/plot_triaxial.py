#!/usr/bin/python3
"""The figures and tables of docs/triaxial.md from the outputs of
    build/emdem run cases/triaxial_iso.toml
Run
    /usr/bin/python3 tools/plot_triaxial.py [--out OUT] [--docs DOCS] [--partial-to-docs]
Table 5.2's sample properties at p'0 (the first row of the shear stage) and the drained
responses against axial strain (Figs. 5.5, 5.6, 5.11, 5.12). A run that has not reached the end
of its shear writes its figures to OUT/triaxial_iso/partial/ unless --partial-to-docs."""
import argparse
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

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("--out", default="out")
ap.add_argument("--docs", default="docs/triaxial")
ap.add_argument("--partial-to-docs", action="store_true")
args = ap.parse_args()
MD = os.path.join(os.path.dirname(os.path.abspath(args.docs)), "triaxial.md")
THESIS = {"Iso": (0.644, 4.69, 0.333, 0.333, -0.002), "Ver": (0.643, 4.68, 0.351, 0.324, 0.097),
          "Hor": (0.645, 4.69, 0.316, 0.342, -0.098)}  # Table 5.2: e0, CN0, Phi_v0, Phi_h0, a0
SHEAR_STAGE = 2
END_STRAIN = 0.45

runs = [("Iso", "triaxial_iso")]
table = ["| sample | source | e0 | CN0 | Phi_v0 | Phi_h0 | a0 | axial strain reached | status |", "|---|---|---|---|---|---|---|---|---|"]
curves = []
for name, folder in runs:
    path = os.path.join(args.out, folder, "series.csv")
    t = THESIS[name]
    table.append(f"| {name} | thesis (Table 5.2) | {t[0]:.3f} | {t[1]:.2f} | {t[2]:.3f} | {t[3]:.3f} | {t[4]:.3f} | 45 % | |")
    if not os.path.exists(path):
        table.append(f"| {name} | emdem | | | | | | | not run |")
        continue
    s = emdem.read_series(path)
    shear = s.where(s["stage"] >= SHEAR_STAGE)
    held = s.where(s["stage"] == SHEAR_STAGE - 1)  # the sample at p'0: the last row before the shear
    if held.rows == 0:
        table.append(f"| {name} | emdem | | | | | | | preparing |")
        continue
    done = shear.rows > 0 and shear["axial_strain"][-1] >= END_STRAIN * (1 - 1e-9)
    reached = f"{100 * shear['axial_strain'][-1]:.1f} %" if shear.rows else "0 %"
    table.append(f"| {name} | emdem (p' = {held['p_Pa'][-1] / 1e3:.2f} kPa) | {held['void_ratio'][-1]:.3f} | "
                 f"{held['coordination_number'][-1]:.2f} | {held['phi_v'][-1]:.3f} | {held['phi_h'][-1]:.3f} | "
                 f"{held['anisotropy_a'][-1]:.3f} | {reached} | {'finished' if done else 'shearing'} |")
    if shear.rows == 0:
        continue
    curves.append((name, shear, done))
docs_blocks.generated(MD, "samples", "\n".join(table))


def path_for(name):
    if all(d for _, _, d in curves) or args.partial_to_docs:
        os.makedirs(args.docs, exist_ok=True)
        return os.path.join(args.docs, name)
    d = os.path.join(args.out, "triaxial_iso", "partial")
    os.makedirs(d, exist_ok=True)
    print(f"{name}: the shear has not finished; written to {d}")
    return os.path.join(d, name)


if curves:
    panels = (("fig_5_5.png", (("q_over_p", "q/p' (eq. 5.9)"), ("volumetric_strain", "volumetric strain (dilation > 0)"))),
              ("fig_5_6.png", (("coordination_number", "coordination number CN"), ("void_ratio", "void ratio e"),
                               ("mean_contact_area_m2", "mean contact area A [m^2]"))),
              ("fig_5_11_5_12.png", (("anisotropy_a", "anisotropy a (eq. 5.8)"), ("a_times_A", "a x A [m^2]"))),
              ("fig_5_8.png", (("resistance_ohm", "bulk resistance [ohm]"),)))
    for fname, cols in panels:
        fig, axes = plt.subplots(1, len(cols), figsize=(4.6 * len(cols), 3.8), squeeze=False)
        for ax, (col, label) in zip(axes[0], cols):
            for name, sh, _ in curves:
                ax.plot(100 * sh["axial_strain"], sh[col], label=name)
            ax.set_xlabel("axial strain [%]")
            ax.set_ylabel(label)
            if col == "resistance_ohm":
                ax.set_yscale("log")
            ax.legend(fontsize=8)
        fig.suptitle(f"Drained triaxial compression, 3,000 spheres (cf. thesis {fname[4:-4].replace('_', '.').replace('.5.', ', 5.')})",
                     fontsize=9)
        fig.tight_layout()
        fig.savefig(path_for(fname), dpi=110)
        plt.close(fig)
    qs = [f"- {name}: q/p' {sh['q_over_p'].max():.3f} at most, {sh['q_over_p'][-1]:.3f} at {100 * sh['axial_strain'][-1]:.1f} % "
          f"axial strain; a {sh['anisotropy_a'][-1]:.3f} there; bulk resistance {sh['resistance_ohm'][0]:.3g} ohm at the start "
          f"of the shear, {sh['resistance_ohm'][-1]:.3g} ohm at the end; largest inertial number {sh['inertial_number'].max():.2g}, "
          f"largest unbalanced-force ratio {sh['unbalanced_force_ratio'].max():.2g}; lateral stress "
          f"{(0.5 * (sh['sigma_x_Pa'] + sh['sigma_y_Pa'])).mean() / 1e3:.2f} kPa on average (held at 100 kPa)."
          for name, sh, _ in curves]
    docs_blocks.generated(MD, "shear", "\n".join(qs))
