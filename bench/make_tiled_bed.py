#!/usr/bin/python3
"""Tiles a settled bed side by side to build settled beds of any size: by default the
20,160-sphere bench bed (bench/data/bed_settled.data, 60 mm square); or an x,y,z,radius CSV
(e.g. from bench/build_bed.sh) whose square side PERIOD_M is given. Writes x,y,z,radius CSV (m).
Usage: make_tiled_bed.py N OUT.csv [SOURCE [PERIOD_M]]
(N is rounded to whole tiles; N below the source's size takes a corner)"""
import math
import sys

n_target, out = int(sys.argv[1]), sys.argv[2]
source = sys.argv[3] if len(sys.argv) > 3 else "bench/data/bed_settled.data"
atoms, in_atoms = [], False
if source.endswith(".csv"):
    for line in list(open(source))[1:]:
        x, y, z, r = line.split(",")[:4]
        atoms.append((float(x), float(y), float(z), float(r)))
    L = float(sys.argv[4])
else:
    for line in open(source):
        body = line.split("#")[0].split()
        if line.startswith("Atoms"):
            in_atoms = True
            continue
        if in_atoms and len(body) == 7:
            _, _, d, _, x, y, z = body
            atoms.append((float(x), float(y), float(z), float(d) / 2))
    L = 0.06
if n_target < len(atoms):  # a corner of one tile: a square cut keeps the bed settled
    side = L * math.sqrt(n_target / len(atoms))
    tiles = [(0, 0)]
    atoms = [a for a in atoms if a[0] < side and a[1] < side]
else:
    k = round(n_target / len(atoms))
    nx = max(1, int(math.sqrt(k)))
    ny = math.ceil(k / nx)
    tiles = [(i, j) for i in range(nx) for j in range(ny)][:k]
with open(out, "w") as f:
    f.write("x,y,z,radius\n")
    for i, j in tiles:
        for x, y, z, r in atoms:
            f.write(f"{x + i * L:.9g},{y + j * L:.9g},{z:.9g},{r:.9g}\n")
print(len(tiles) * len(atoms))
