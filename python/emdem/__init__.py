"""Readers for what emdem writes (series.csv, VTK snapshots and their .pvd collections, a
sweep's summary.csv), as NumPy arrays. Use Debian's /usr/bin/python3 with python3-numpy:

    import sys; sys.path.insert(0, "python")
    import emdem
    s = emdem.read_series("out/hpt_electric/series.csv")
    s["time_s"], s["resistance_ohm"]          # columns keep their units in their names
    snap = emdem.read_vtp("out/hpt_electric/particles_000025000.vtp")
    snap["points"], snap["potential_V"]

    ck = emdem.read_checkpoint("out/hpt_c2/checkpoint_000224300.bin")
    ck.particles["x_m"], ck.bonds["broken"], ck.walls[0]["force_N"]

emdem.fabric has the rose diagram of contact directions (thesis Fig. 5.10); emdem.network re-solves
a checkpoint's network with other resistivities through `emdem network`.

The engine itself, where the build made emdem/_engine (pybind11-dev present):

    sim = emdem.Simulation("cases/collision_pair.toml", threads=1)
    sim.step(500); sim.x, sim.v                # NumPy views of the engine's arrays
    sim.wall("top").velocity = (0, 0, -0.05)   # between steps
    sim.run(out="out/x")                       # on to the case's end, with its outputs
    emdem.run("cases/settle_box.toml")         # as `emdem run` does
"""
from .readers import Series, open_series, read_series, read_summary, summary_members, read_vtp, read_pvd, read_run_log, read_run_threads, run_log_resumed, latest_checkpoint, wall_gap  # noqa: F401
from .checkpoint import Checkpoint, read_checkpoint  # noqa: F401,E402
from . import fabric  # noqa: F401,E402
from .kept import keep, derived, has_series, first_run, case_run, sweep_members  # noqa: F401,E402
from .cli import network  # noqa: F401,E402
try:  # the compiled engine, where the build made it
    from ._engine import Simulation, Wall, Error, run  # noqa: F401,E402
except ImportError:
    pass
