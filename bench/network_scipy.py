#!/usr/bin/python3
"""Solves a system exported by `emdem network --export DIR` with SciPy's spsolve (what
researchers use today) and prints its time and the resistance from the solution.
For a unit source voltage, the source current is sum_k b_k (1 - V_k), R = 1 / I."""
import sys
import time

import numpy as np
import scipy.io
import scipy.sparse
import scipy.sparse.linalg

d = sys.argv[1]
K = scipy.sparse.csc_matrix(scipy.io.mmread(f"{d}/conductance.mtx"))
b = np.asarray(scipy.io.mmread(f"{d}/rhs.mtx")).ravel()
t0 = time.perf_counter()
V = scipy.sparse.linalg.spsolve(K, b)
t = time.perf_counter() - t0
current = float(np.dot(b, 1.0 - V))
print(f"scipy_seconds = {t:.4f}")
print(f"scipy_resistance_ohm = {1.0 / current:.15g}")
