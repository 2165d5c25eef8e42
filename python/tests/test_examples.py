"""The worked examples of python/examples run as a user runs them, on runs made here, their
printed results checked against what they compute from first principles: the rebound ratio of
a head-on collision equals the restitution coefficient the contact law is given (Tsuji damping),
the resistance of Hertz contacts falls with load no faster than the constriction alone
(F^(-1/3)), and the contact forces of a settled column of spheres are the weights above each
contact. engine_force_histogram.py is left out: it runs the whole default case (about a minute)."""
import math
import os
import re
import subprocess
import sys

import pytest

from conftest import EMDEM, GLASS

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def example(name, *args, cwd=ROOT):
    """The example's output, run by Debian's interpreter from `cwd` (the package on its path)."""
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "python"), EMDEM_BIN=EMDEM)
    r = subprocess.run([sys.executable, os.path.join(ROOT, "python", "examples", name), *map(str, args)],
                       cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def number(pattern, text):
    m = re.search(pattern, text)
    assert m, f"'{pattern}' not in: {text}"
    return float(m.group(1))


def test_restitution_study():
    rows = [line.split() for line in example("restitution_study.py").splitlines()[1:]]
    assert len(rows) == 5
    for given, ratio in rows:
        # the rebound ratio a pair's Tsuji damping gives is its restitution coefficient, to the
        # step's discretisation of the half-period (about 1e-3 here)
        assert float(ratio) == pytest.approx(float(given), abs=0.01)


def test_engine_force_resistance():
    slope = number(r"d ln R / d ln F = (-?[0-9.]+)", example("engine_force_resistance.py"))
    # the constriction falls as F^(-1/3); the spheres' own resistance changes only with the
    # log of the overlap, so the sum falls, but no faster
    assert -1 / 3 - 0.005 < slope < 0


def test_force_resistance(tmp_path, emdem_tools):
    emdem_cli, _ = emdem_tools
    emdem_cli("run", os.path.join(ROOT, "cases", "rig_bead_chain.toml"), "--out",
              tmp_path / "out" / "rig_bead_chain", "--threads", 1, "--quiet")
    slope = number(r"d ln R / d ln F = (-?[0-9.]+)", example("force_resistance.py", cwd=tmp_path))
    assert -1 / 3 - 0.005 < slope < 0


COLUMN = """
[simulation]
duration = "20 ms"
dt_fraction = 0.1
gravity = [0, 0, "-9.81 m/s^2"]
local_damping = 0.5
[domain]
min = ["-10 mm", "-10 mm", "-1 mm"]
max = ["10 mm", "10 mm", "10 mm"]
""" + GLASS + """[[particles]]
source = "list"
material = "glass"
radius = "1 mm"
positions = [[0, 0, "1 mm"], [0, 0, "3 mm"], [0, 0, "5 mm"]]
[[walls]]
name = "floor"
type = "plane"
material = "glass"
point = [0, 0, 0]
normal = [0, 0, 1]
[output]
vtk_interval = "20 ms"
"""


def test_force_histogram(tmp_path, emdem_tools):
    _, run_case = emdem_tools
    out = run_case(tmp_path, "column", COLUMN)
    text = example("force_histogram.py", out, tmp_path / "hist.png")
    mg = 2500 * 4 / 3 * math.pi * 1e-9 * 9.81
    # three spheres settled in a column: the two pair contacts carry one and two weights (the
    # example prints three digits)
    assert number(r": ([0-9]+) contacts", text) == 2
    assert number(r"mean normal force ([0-9.e+-]+) N", text) == pytest.approx(1.5 * mg, rel=3e-3)
    assert number(r"largest ([0-9.e+-]+) N", text) == pytest.approx(2 * mg, rel=3e-3)
    assert (tmp_path / "hist.png").stat().st_size > 1000


def test_sweep_table(tmp_path):
    (tmp_path / "summary.csv").write_text(
        "family,member,status,rows,resistance_ohm_final,thesis_resistance_ohm\n"
        "b,b0,finished,12,1.5e8,58000\nb,b1,finished,10,0.001,\nb,b2,running,3,,\n")
    lines = example("sweep_table.py", tmp_path, "resistance_ohm").splitlines()
    assert [line.split() for line in lines] == [["b0", "1.5e+08", "thesis", "5.8e+04"], ["b1", "0.001"],
                                                ["b2", "running"]]
