#!/usr/bin/python3
"""The force-resistance curve of two nickel balls between copper pads (thesis 4.4.1.2), stepped
from Python: every 500 steps the servo pad's load and the network's resistance, then the
slope of ln R against ln F (the Holm constriction term, eq. 4.2, alone goes as F^(-1/3); the
spheres' own resistance, eqs. 4.9 and 4.13, changes only with the log of the overlap and
flattens it).
Usage (from the repository root): /usr/bin/python3 python/examples/engine_force_resistance.py"""
import sys

import numpy as np

sys.path.insert(0, "python")
import emdem  # noqa: E402

sim = emdem.Simulation("cases/rig_particle_pair.toml", threads=1)
top = sim.wall("top")
load, res = [], []
while sim.step_count + 500 <= sim.steps:
    sim.step(500)
    net = sim.solve_network()
    if not net["open"]:
        load.append(top.force_N[2])  # the balls push the top pad up
        res.append(net["resistance_ohm"])
load, res = np.array(load), np.array(res)
for f, r in zip(load[::8], res[::8]):
    print(f"F = {f:8.3f} N   R = {r * 1e3:8.4f} mOhm")
slope = np.polyfit(np.log(load[load > 1]), np.log(res[load > 1]), 1)[0]
print(f"d ln R / d ln F = {slope:.3f} over {load[load > 1].min():.3g}-{load.max():.3g} N (constriction alone: -1/3)")
