#!/usr/bin/python3
"""The contact normal forces of the settled box (cases/settle_box.toml) straight from the
engine's arrays, on log bins: no snapshot written or parsed.
Usage (from the repository root): /usr/bin/python3 python/examples/engine_force_histogram.py [PNG]"""
import sys

import numpy as np

sys.path.insert(0, "python")
import emdem  # noqa: E402

sim = emdem.Simulation("cases/settle_box.toml")
sim.step(sim.steps)
c = sim.contacts()
f = np.concatenate([c["normal_force_N"], c["wall_normal_force_N"]])
counts, edges = np.histogram(f, bins=np.logspace(np.log10(f.min()), np.log10(f.max()), 13))
print(f"{len(c['i'])} particle contacts, {len(c['wall'])} wall contacts; mean normal force {f.mean():.3g} N")
for n, a, b in zip(counts, edges, edges[1:]):
    print(f"{a:10.3g} - {b:10.3g} N  {n:6d}")
if len(sys.argv) > 1:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.hist(f, bins=edges)
    ax.set_xscale("log")
    ax.set_xlabel("contact normal force (N)")
    ax.set_ylabel("contacts")
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=120)
