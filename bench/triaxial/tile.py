#!/usr/bin/python3
"""Tiles a periodic LAMMPS data file (atom_style sphere, as `emdem export` writes it) n x n x n
times: a larger periodic sample of the same packing, for timing runs at another size.
    tile.py IN.data OUT.data N"""
import sys

src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
lines = open(src).read().split("\n")
box = {}
atoms, vels = [], []
section = None
for ln in lines:
    parts = ln.split()
    if len(parts) == 4 and parts[2].endswith("lo"):
        box[parts[2][0]] = (float(parts[0]), float(parts[1]))
    elif ln.startswith("Atoms"):
        section = atoms
    elif ln.startswith("Velocities"):
        section = vels
    elif section is not None and len(parts) == 7:
        section.append(parts)
length = {a: box[a][1] - box[a][0] for a in "xyz"}
out = [f"LAMMPS data file: {src} tiled {n} x {n} x {n}", "", f"{len(atoms) * n ** 3} atoms", "1 atom types", ""]
for a in "xyz":
    out.append(f"{box[a][0]!r} {box[a][0] + n * length[a]!r} {a}lo {a}hi")
out += ["", "Atoms # sphere", ""]
k = 0
for i in range(n):
    for j in range(n):
        for m in range(n):
            for at in atoms:
                k += 1
                x = float(at[4]) + i * length["x"]
                y = float(at[5]) + j * length["y"]
                z = float(at[6]) + m * length["z"]
                out.append(f"{k} {at[1]} {at[2]} {at[3]} {x!r} {y!r} {z!r}")
out += ["", "Velocities", ""]
k = 0
for _ in range(n ** 3):
    for v in vels:
        k += 1
        out.append(f"{k} " + " ".join(v[1:]))
open(dst, "w").write("\n".join(out) + "\n")
