#!/usr/bin/python3
"""Runs emdem pack on the shipped Voro-Pack examples and draws docs/pack/*.png:
convergence.png (gamma, eq. 3.5, per Lloyd step; thesis Fig. 3.15b), fsd.png (target against
produced fragment size distribution with R^2; thesis Fig. 3.17) and cluster.png (the STL grain's
fragments; thesis Fig. 3.16d), and the results table between docs/pack.md's
<!-- generated:pack --> markers. Usage: /usr/bin/python3 tools/plot_pack.py [build/emdem]"""
import csv
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docs_blocks  # noqa: E402
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EMDEM = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "emdem")
OUT = os.path.join(ROOT, "out", "pack")
DOCS = os.path.join(ROOT, "docs", "pack")
PSD = os.path.join(ROOT, "cases", "pack", "lognormal_50_500um.csv")
STL = os.path.join(ROOT, "cases", "pack", "grain_1mm.stl")

RUNS = [  # name, shape, extra arguments, label
    ("sphere", "sphere:1mm", [], "sphere 1 mm"),
    ("sphere_plain", "sphere:1mm", ["--plain-lloyd"], "sphere 1 mm, plain Lloyd (thesis scheme)"),
    ("compact", "ellipsoid:1.1mm,1mm,0.9mm", [], "compact 1.1 x 1 x 0.9 mm"),
    ("elongated", "ellipsoid:1.6mm,0.8mm,0.8mm", [], "elongated 1.6 x 0.8 x 0.8 mm"),
    ("flat", "ellipsoid:1.2mm,1.2mm,0.6mm", [], "flat 1.2 x 1.2 x 0.6 mm"),
    ("stl", "stl:" + STL, ["--stl-scale", "0.001"], "STL grain 1 mm (1280 triangles)"),
]


def read(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main():
    os.makedirs(OUT, exist_ok=True)
    os.makedirs(DOCS, exist_ok=True)
    res = {}
    for name, shape, extra, label in RUNS:
        out = os.path.join(OUT, name + ".csv")
        text = subprocess.run([EMDEM, "pack", "--shape", shape, "--psd", PSD, "--seed", "1", "--out", out] + extra,
                              check=True, capture_output=True, text=True).stdout
        r2 = float(text.split("R^2 = ")[1].split()[0])
        rmse = float(text.split("RMSE = ")[1].split()[0])
        n = int(text.splitlines()[1].split()[0])
        res[name] = dict(label=label, r2=r2, rmse=rmse, n=n, fsd=read(os.path.join(OUT, name + "_fsd.csv")),
                         conv=read(os.path.join(OUT, name + "_convergence.csv")), cluster=read(out))
        print(f"{name}: {n} fragments, R^2 = {r2:.4f}, RMSE = {rmse:.2f} %")
    docs_blocks.generated(os.path.join(ROOT, "docs", "pack.md"), "pack",
                          "| shape | fragments | R^2 | RMSE (%) |\n|---|---|---|---|\n" +
                          "\n".join(f"| {r['label']} | {r['n']} | {r['r2']:.4f} | {r['rmse']:.2f} |" for r in res.values()))

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for name, style in (("sphere", "-"), ("sphere_plain", "--")):
        c = res[name]["conv"]
        ax.semilogy([int(r["iteration"]) for r in c], [float(r["gamma_m"]) * 1e6 for r in c], style,
                    label=res[name]["label"])
    grow = [int(r["iteration"]) for r in res["sphere"]["conv"] if float(r["weight_scale"]) < 1]
    ax.axvspan(0.5, max(grow) + 0.5, color="0.9", label="weights growing")
    ax.set_xlabel("Lloyd step")
    ax.set_ylabel(r"$\gamma$ = mean centroid shift (eq. 3.5), $\mu$m")
    ax.legend()
    ax.set_title("Voro-Pack relaxation, 1 mm sphere, 50-500 um fragments")
    fig.tight_layout()
    fig.savefig(os.path.join(DOCS, "convergence.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(6.8, 4.6))
    fsd = res["sphere"]["fsd"]
    ax.semilogx([float(r["size_um"]) for r in fsd], [float(r["target_percent_passing"]) for r in fsd], "ko-", lw=2,
                label="target (input CSV)")
    for name in res:
        f = res[name]["fsd"]
        ax.semilogx([float(r["size_um"]) for r in f], [float(r["produced_percent_passing"]) for r in f], ".--",
                    label=f"{res[name]['label']}: {res[name]['n']} fragments, R$^2$ {res[name]['r2']:.3f}")
    ax.set_xlabel(r"fragment size, $\mu$m")
    ax.set_ylabel("cumulative % passing by volume")
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(DOCS, "fsd.png"), dpi=120)

    fig = plt.figure(figsize=(5.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    cl = res["stl"]["cluster"]
    xs = [float(r["x"]) * 1e3 for r in cl]
    ys = [float(r["y"]) * 1e3 for r in cl]
    zs = [float(r["z"]) * 1e3 for r in cl]
    rs = [float(r["radius"]) * 1e3 for r in cl]
    ax.scatter(xs, ys, zs, s=[(300 * r) ** 2 for r in rs], c=rs, cmap="viridis", alpha=0.8, depthshade=True)
    ax.set_xlabel("x, mm")
    ax.set_ylabel("y, mm")
    ax.set_zlabel("z, mm")
    ax.set_title(f"STL grain: {len(cl)} fragments (colour: radius)")
    fig.tight_layout()
    fig.savefig(os.path.join(DOCS, "cluster.png"), dpi=120)


if __name__ == "__main__":
    main()
