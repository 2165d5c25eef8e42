#!/usr/bin/python3
"""A periodic cell of 1,200 overlapping spheres of 1.6-2.4 mm for the periodic-circuit test
(tests/lammps/check.sh periodic): centres placed one by one at random (seed 7) at least
0.85 of a contact distance from every other centre across the periodic faces, so that many
pairs touch and none overlaps deeply; written as a LAMMPS data file (atom_style sphere).
No mechanics: emdem and emdem-lammps solve the network of this state as it is.
Usage: make_cell.py OUT.data"""
import random
import sys

L, n = 0.02, 1200
rng = random.Random(7)
pts = []
while len(pts) < n:
    r = rng.uniform(0.8e-3, 1.2e-3)
    p = [rng.uniform(0, L) for _ in range(3)]
    ok = True
    for q in pts:
        d2 = 0.0
        for k in range(3):
            dx = abs(p[k] - q[k])
            dx = min(dx, L - dx)
            d2 += dx * dx
        if d2 < (0.85 * (r + q[3])) ** 2:
            ok = False
            break
    if ok:
        pts.append(p + [r])
with open(sys.argv[1], "w") as f:
    f.write(f"periodic cell for the emdem-lammps periodic test\n\n{n} atoms\n1 atom types\n\n0 {L} xlo xhi\n0 {L} ylo yhi\n0 {L} zlo zhi\n\nAtoms # sphere\n\n")
    for i, (x, y, z, r) in enumerate(pts):
        f.write(f"{i + 1} 1 {2 * r!r} 2500 {x!r} {y!r} {z!r}\n")
