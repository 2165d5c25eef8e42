#!/usr/bin/python3
"""Writes an irregular closed grain surface (a subdivided icosahedron whose radius is perturbed
by a few smooth random harmonics) as ASCII STL in mm: a stand-in for a scanned sand grain.
Usage: /usr/bin/python3 tools/make_grain_stl.py OUT.stl [diameter_mm] [seed]"""
import math
import random
import sys


def icosphere(levels):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    v = [tuple(c / math.sqrt(sum(x * x for x in p)) for c in p) for p in v]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7),
         (9, 8, 1)]
    for _ in range(levels):
        mid = {}

        def m(a, b):
            k = (min(a, b), max(a, b))
            if k not in mid:
                p = [(v[a][i] + v[b][i]) / 2 for i in range(3)]
                n = math.sqrt(sum(x * x for x in p))
                v.append(tuple(x / n for x in p))
                mid[k] = len(v) - 1
            return mid[k]

        nf = []
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return v, f


def main():
    out = sys.argv[1]
    d = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
    rng = random.Random(int(sys.argv[3]) if len(sys.argv) > 3 else 1)
    v, f = icosphere(3)
    waves = [(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1), rng.uniform(0, 2 * math.pi), rng.uniform(1.0, 3.0))
             for _ in range(6)]
    axes = (1.15, 1.0, 0.85)
    pts = []
    for p in v:
        s = 1.0
        for a, b, c, ph, k in waves:
            n = math.sqrt(a * a + b * b + c * c)
            s += 0.06 * math.sin(k * (a * p[0] + b * p[1] + c * p[2]) / n * math.pi + ph)
        pts.append(tuple(0.5 * d * s * axes[i] * p[i] for i in range(3)))
    with open(out, "w") as fh:
        fh.write("solid grain\n")
        for a, b, c in f:
            fh.write(" facet normal 0 0 0\n  outer loop\n")
            for k in (a, b, c):
                fh.write("   vertex %.6f %.6f %.6f\n" % pts[k])
            fh.write("  endloop\n endfacet\n")
        fh.write("endsolid grain\n")


if __name__ == "__main__":
    main()
