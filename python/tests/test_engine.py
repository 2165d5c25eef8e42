"""The compiled engine (emdem._engine) from Python, against closed forms and against the CLI:
a head-on collision keeps momentum and returns e^2 of its kinetic energy; arrays are views
(a velocity written from Python moves the particle by v dt); a wall motion set between steps
moves the wall by v t exactly; the network of a state solved from Python is the one
`emdem network` solves for the same state's checkpoint, also read back into Python and
re-solved at another resistivity (a checkpoint's contact forces refused until evaluated); a run
continued from Python ends
bit-identical to an uninterrupted `emdem run`, also straight from a checkpoint (continued, or
as the case's start with from_state)."""
import os

import emdem
import numpy as np
import pytest

from conftest import EMDEM, GLASS

if not hasattr(emdem, "Simulation"):
    pytest.skip("emdem._engine was not built (pybind11-dev missing)", allow_module_level=True)

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
CASES = os.path.join(ROOT, "cases")

LONE = """
[simulation]
name = "lone"
steps = 1000
dt = "1e-7 s"
gravity = [0, 0, 0]
[domain]
min = ["-5 mm", "-5 mm", "-5 mm"]
max = ["5 mm", "5 mm", "5 mm"]
""" + GLASS + """[[particles]]
source = "list"
material = "glass"
radius = "0.5 mm"
positions = [[0, 0, 0]]
[[walls]]
name = "lid"
type = "plane"
material = "glass"
point = [0, 0, "4 mm"]
normal = [0, 0, -1]
"""


def test_collision_keeps_momentum_and_returns_e_squared():
    sim = emdem.Simulation(os.path.join(CASES, "collision_pair.toml"), threads=1)
    ke0 = sim.kinetic_energy
    p0 = (sim.mass[:, None] * sim.v).sum(axis=0)
    sim.step(sim.steps)
    assert sim.step_count == sim.steps
    # Tsuji damping gives the restitution coefficient 0.5 of the case: kinetic energy e^2 = 0.25
    # of the initial (the C++ contact tests hold the speed ratio to 0.5 %, so 1 % here)
    assert sim.kinetic_energy / ke0 == pytest.approx(0.25, rel=0.01)
    p1 = (sim.mass[:, None] * sim.v).sum(axis=0)
    np.testing.assert_allclose(p1, p0, atol=1e-12 * np.abs(sim.mass * 0.5).sum())


def test_arrays_are_views_of_the_engine():
    sim = emdem.Simulation.from_text(LONE, threads=1)
    x = sim.x
    assert not x.flags.writeable and sim.v.flags.writeable
    x0 = x.copy()
    sim.v[0] = (0.01, -0.02, 0.0)  # written into the engine's memory
    sim.step(10)
    # the same view now shows the moved particle: x0 + v t (no force on a lone sphere)
    np.testing.assert_allclose(x[0], x0[0] + np.array([0.01, -0.02, 0.0]) * 10 * sim.dt, rtol=0, atol=1e-15)
    assert np.shares_memory(x, sim.x)


def test_wall_motion_set_between_steps():
    sim = emdem.Simulation.from_text(LONE, threads=1)
    lid = sim.wall("lid")
    assert [w.name for w in sim.walls] == ["lid"]
    sim.step(100)
    assert np.all(lid.displacement_m == 0)
    lid.velocity = (0, 0, -0.01)
    sim.step(200)
    np.testing.assert_allclose(lid.displacement_m, [0, 0, -0.01 * 200 * sim.dt], rtol=1e-12, atol=0)
    lid.angular_velocity = 2.0
    sim.step(50)
    assert lid.angle_rad == pytest.approx(2.0 * 50 * sim.dt, rel=1e-12)
    with pytest.raises(emdem.Error, match="no wall of that name"):
        sim.wall("floor")


def test_network_from_python_is_the_cli_network(tmp_path):
    sim = emdem.Simulation(os.path.join(CASES, "rig_particle_pair.toml"), threads=1)
    sim.step(20000)  # the servo has pressed the balls together
    net = sim.solve_network()
    assert net["solved"] and not net["open"] and net["resistance_ohm"] > 0
    assert net["potential_V"].shape == (2,)
    ck = str(tmp_path / "state.bin")
    sim.write_checkpoint(ck)
    assert net["resistance_ohm"] == pytest.approx(emdem.network(ck, binary=EMDEM)[1], rel=1e-9)


def test_network_of_a_checkpoint_and_another_resistivity(tmp_path):
    sim = emdem.Simulation(os.path.join(CASES, "rig_particle_pair.toml"), threads=1)
    sim.step(20000)
    ck = str(tmp_path / "state.bin")
    sim.write_checkpoint(ck)
    saved = emdem.Simulation.from_checkpoint(ck, threads=1)
    # a checkpoint holds the springs, not the contact forces: asked before they are known, it says so
    for ask in (saved.solve_network, saved.contacts):
        with pytest.raises(emdem.Error, match="not known before its first step"):
            ask()
    saved.evaluate_forces()
    assert saved.solve_network()["resistance_ohm"] == pytest.approx(emdem.network(ck, binary=EMDEM)[1], rel=1e-9)
    assert len(saved.contacts()["wall"]) == 2  # each ball on its pad
    # the same state at another resistivity, as emdem network --resistivity solves it
    saved.set_resistivity("nickel", 3e-7)
    assert saved.solve_network()["resistance_ohm"] == pytest.approx(
        emdem.network(ck, {"nickel": 3e-7}, EMDEM)[1], rel=1e-9)
    with pytest.raises(emdem.Error, match="no material named 'nickle'.*nickel, copper"):
        saved.set_resistivity("nickle", 1e-7)
    with pytest.raises(emdem.Error, match="positive and finite"):
        saved.set_resistivity("nickel", -1.0)


def test_run_continued_from_python_matches_the_cli(tmp_path, emdem_tools):
    emdem_cli, _ = emdem_tools
    whole = tmp_path / "cli"
    emdem_cli("run", os.path.join(CASES, "collision_pair.toml"), "--out", whole, "--threads", 1, "--quiet")
    sim = emdem.Simulation(os.path.join(CASES, "collision_pair.toml"), threads=1)
    sim.step(300)
    r = sim.run(out=str(tmp_path / "py"), threads=1)
    assert r["steps"] == sim.steps - 300
    s = emdem.read_series(str(tmp_path / "py" / "series.csv"))
    assert s["step"][0] == 300 and s["step"][-1] == sim.steps
    a = emdem.read_checkpoint(emdem.latest_checkpoint(str(whole)))
    b = emdem.read_checkpoint(r["last_checkpoint"])
    for k in ("x_m", "v_m_per_s"):
        np.testing.assert_array_equal(a.particles[k], b.particles[k])


def test_run_in_parts_by_steps_ends_as_the_cli_run(tmp_path, emdem_tools):
    emdem_cli, _ = emdem_tools
    whole = tmp_path / "cli"
    emdem_cli("run", os.path.join(CASES, "collision_pair.toml"), "--out", whole, "--threads", 1, "--quiet")
    sim = emdem.Simulation(os.path.join(CASES, "collision_pair.toml"), threads=1)
    first = sim.run(out=str(tmp_path / "py"), threads=1, steps=250)
    assert first["steps"] == 250 and first["cut"]
    assert first["last_checkpoint"].endswith("checkpoint_000000250.bin")
    rest = sim.run(out=str(tmp_path / "py2"), threads=1)
    assert rest["steps"] == sim.steps - 250 and not rest["cut"]
    a = emdem.read_checkpoint(emdem.latest_checkpoint(str(whole)))
    b = emdem.read_checkpoint(rest["last_checkpoint"])
    for k in ("x_m", "v_m_per_s"):
        np.testing.assert_array_equal(a.particles[k], b.particles[k])
    with pytest.raises(emdem.Error, match="steps"):
        sim.run(out=str(tmp_path / "py3"), steps=-1)


def test_checkpoint_run_without_a_step_ends_as_the_uninterrupted_run(tmp_path):
    """A state with pressed contacts, run straight from its checkpoint (no step from Python first),
    both continued (from_checkpoint) and as its own case's start (from_state): the series begins
    with the first row after the state, and the run ends on the uninterrupted run's state (made
    by this module too: the CLI under test may be another build, whose last digits differ)."""
    case = os.path.join(CASES, "rig_particle_pair.toml")
    whole = tmp_path / "whole"
    emdem.Simulation(case, threads=1).run(out=str(whole), threads=1)
    cks = sorted(f for f in os.listdir(whole) if f.startswith("checkpoint_"))
    mid = str(whole / cks[len(cks) // 2])
    end = emdem.read_checkpoint(emdem.latest_checkpoint(str(whole)))
    for tag, sim in (("continued", emdem.Simulation.from_checkpoint(mid, threads=1)),
                     ("from_state", emdem.Simulation(case, threads=1, from_state=mid))):
        start = sim.step_count
        r = sim.run(out=str(tmp_path / tag), threads=1)
        s = emdem.read_series(str(tmp_path / tag / "series.csv"))
        assert s["step"][0] > start, tag
        b = emdem.read_checkpoint(r["last_checkpoint"])
        for k in ("x_m", "v_m_per_s"):
            np.testing.assert_array_equal(end.particles[k], b.particles[k], err_msg=tag)


def test_bad_case_is_an_error_naming_the_place():
    with pytest.raises(emdem.Error, match=r"case.toml:\d+"):
        emdem.Simulation.from_text(LONE.replace('poisson_ratio = 0.23', 'poisson_ratio = 0.5'))
