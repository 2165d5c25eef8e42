#!/usr/bin/python3
"""The bed of tests/lammps/bed.toml solved independently of emdem's code: the touching pairs by
a k-d tree, eqs. 4.9-4.15 written out again with NumPy, the floor as the sink and the atoms
with 34.5 mm <= z <= 50 mm held at 1 V, the reduced Laplacian solved by SciPy's spsolve; prints
R (ohm) for a unit source. Usage: independent.py BED.data"""
import sys

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla
from scipy.spatial import cKDTree

rows, in_atoms = [], False
for line in open(sys.argv[1]):
    body = line.split("#")[0].split()
    if line.startswith("Atoms"):
        in_atoms = True
    elif in_atoms and len(body) == 7:
        rows.append([float(v) for v in body])
a = np.array(rows)
r, x = a[:, 2] / 2, a[:, 4:7]
E, nu, rho = 1e8, 0.3, 1.7e-8
e_star = E / (2 * (1 - nu * nu))  # two spheres of one material (eq. 2.9)


def contact_radius(fn, r_star):  # eq. 4.3
    return (3 * fn * r_star / (4 * e_star)) ** (1 / 3)


pairs = cKDTree(x).query_pairs(2 * r.max(), output_type="ndarray")
i, j = pairs[:, 0], pairs[:, 1]
L = np.linalg.norm(x[i] - x[j], axis=1)
delta = r[i] + r[j] - L
touch = delta > 0
i, j, L, delta = i[touch], j[touch], L[touch], delta[touch]
r_star = r[i] * r[j] / (r[i] + r[j])
fn = 4 / 3 * e_star * np.sqrt(r_star) * delta ** 1.5


def sphere(ri, rj, L):  # eq. 4.9
    D = (ri * ri - rj * rj + L * L) / (2 * L)
    return rho / (2 * np.pi * ri) * np.log((ri + D) / (ri - D))


g = 1 / (sphere(r[i], r[j], L) + 2 * rho / (4 * contact_radius(fn, r_star)) + sphere(r[j], r[i], L))  # eq. 4.11
dw = r - x[:, 2]  # overlap with the floor z = 0
w = dw > 0
fw = 4 / 3 * e_star * np.sqrt(r[w]) * dw[w] ** 1.5
gw = 1 / (rho / (2 * np.pi * r[w]) * np.log((2 * r[w] - dw[w]) / dw[w]) + 2 * rho / (4 * contact_radius(fw, r[w])))  # eq. 4.15

n = len(r)
src = (x[:, 2] >= 0.0345) & (x[:, 2] <= 0.05)
free = ~src
index = -np.ones(n, int)
index[free] = np.arange(free.sum())
diag = np.zeros(n)
np.add.at(diag, i, g)
np.add.at(diag, j, g)
np.add.at(diag, np.where(w)[0], gw)
both = free[i] & free[j]
K = sp.coo_matrix((np.r_[-g[both], -g[both]], (np.r_[index[i[both]], index[j[both]]], np.r_[index[j[both]], index[i[both]]])),
                  shape=(free.sum(),) * 2).tocsr() + sp.diags(diag[free])
rhs = np.zeros(n)
np.add.at(rhs, i[src[j] & free[i]], g[src[j] & free[i]])
np.add.at(rhs, j[src[i] & free[j]], g[src[i] & free[j]])
V = np.ones(n)
V[free] = sla.spsolve(K.tocsc(), rhs[free])
power = np.sum(g * (V[i] - V[j]) ** 2) + np.sum(gw * V[w] ** 2)
print(repr(1 / power))
