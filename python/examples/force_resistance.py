#!/usr/bin/python3
"""Resistance against load of the 41-bead chain (thesis 4.4.2.1) from its series, with the
F^(-1/3) slope of Hertz contacts fitted on the quasi-static rows.
Run after: build/emdem run cases/rig_bead_chain.toml"""
import sys

import numpy as np

sys.path.insert(0, "python")
import emdem  # noqa: E402

s = emdem.read_series("out/rig_bead_chain/series.csv")
q = s.where((s["quasi_static"] == 1) & (s["load_N"] > 1))
slope = np.polyfit(np.log(q["load_N"]), np.log(q["resistance_ohm"]), 1)[0]
print(f"{q.rows} quasi-static rows, {q['load_N'].min():.3g}-{q['load_N'].max():.3g} N; "
      f"d ln R / d ln F = {slope:.3f} (Hertz contacts: -1/3)")
