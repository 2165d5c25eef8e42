#!/usr/bin/python3
"""A parameter study as a Python loop: the head-on collision of cases/collision_pair.toml for
five restitution coefficients, each run to separation in the engine, the measured rebound
speed ratio beside the coefficient the contact law was given (Tsuji damping, thesis eq. 2.9).
Usage (from the repository root): /usr/bin/python3 python/examples/restitution_study.py"""
import sys

import numpy as np

sys.path.insert(0, "python")
import emdem  # noqa: E402

base = open("cases/collision_pair.toml").read()
print(" e given   rebound ratio")
for e in (0.1, 0.3, 0.5, 0.7, 0.9):
    sim = emdem.Simulation.from_text(base.replace("restitution = 0.5", f"restitution = {e}"),
                                     "cases/collision_pair.toml", threads=1)
    v0 = sim.v[1, 0] - sim.v[0, 0]
    sim.step(sim.steps)
    print(f"{e:8.2f}   {(sim.v[0, 0] - sim.v[1, 0]) / v0:13.4f}")
