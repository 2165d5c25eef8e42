#!/usr/bin/python3
"""A histogram of the contact normal forces of the last contact snapshot of a run (the force
network of contacts_*.vtp), on log bins, with its mean.
Usage: /usr/bin/python3 python/examples/force_histogram.py out/hpt_electric [out.png]"""
import sys

import numpy as np

sys.path.insert(0, "python")
import emdem  # noqa: E402

folder = sys.argv[1]
t, path = emdem.read_pvd(f"{folder}/contacts.pvd")[-1]
f = emdem.read_vtp(path)["normal_force_N"]
f = f[f > 0]
counts, edges = np.histogram(f, bins=np.logspace(np.log10(f.min()), np.log10(f.max()), 25))
print(f"t = {t:g} s: {f.size} contacts, mean normal force {f.mean():.3g} N, largest {f.max():.3g} N")
if len(sys.argv) > 2:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.stairs(counts, edges)
    plt.xscale("log")
    plt.xlabel("contact normal force [N]")
    plt.ylabel("contacts")
    plt.savefig(sys.argv[2], dpi=100)
