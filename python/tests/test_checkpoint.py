"""The checkpoint reader against a run made here: a bonded grain settling on a plate. What it
reads is compared with what emdem itself writes from the same checkpoint (`emdem export
--format csv`: positions, radii, materials), with the run's own series (the step, the time)
and with the bookkeeping of the state (bond ends are particle ids, pair rows fit the pair
list); a damaged copy is refused."""
import csv
import os

import emdem
import numpy as np
import pytest

CASE = """
[simulation]
name = "grain"
duration = "0.2 ms"
dt_fraction = 0.2
gravity = [0, 0, "-9.81 m/s^2"]
[domain]
min = ["-2 mm", "-2 mm", "-0.5 mm"]
max = ["2 mm", "2 mm", "3 mm"]
[[materials]]
name = "silica"
youngs_modulus = "70 MPa"
poisson_ratio = 0.25
density = "2650 kg/m^3"
[[materials]]
name = "steel"
youngs_modulus = "200 GPa"
poisson_ratio = 0.3
density = "7850 kg/m^3"
[[interactions]]
materials = ["silica", "silica"]
restitution = 0.5
friction = 0.5
rolling_friction = 0.01
[[interactions]]
materials = ["silica", "steel"]
restitution = 0.5
friction = 0.5
[[clusters]]
material = "silica"
template = { type = "sphere", diameter = "1 mm", fragment_diameter = "0.2 mm" }
bond = { normal_stiffness = "1e10 N/m^3", tensile_strength = "1e8 Pa" }
positions = [[0, 0, "0.5005 mm"]]
[[walls]]
name = "plate"
type = "plane"
material = "steel"
point = [0, 0, 0]
normal = [0, 0, 1]
[output]
series_interval = "0.05 ms"
checkpoint_interval = "0.1 ms"
"""


@pytest.fixture(scope="module")
def run(tmp_path_factory, emdem_tools):
    cli, run_case = emdem_tools
    tmp = tmp_path_factory.mktemp("checkpoint")
    out = run_case(tmp, "grain", CASE)
    ck = emdem.latest_checkpoint(str(out))
    exported = tmp / "state.csv"
    cli("export", ck, "--out", exported, "--format", "csv")
    return out, ck, exported


def test_particles_match_the_export(run):
    out, ck, exported = run
    c = emdem.read_checkpoint(ck)
    assert c.version == 7
    p = c.particles
    with open(exported) as f:
        rows = list(csv.DictReader(f))
    n = len(rows)
    assert n > 20 and p["x_m"].shape == (n, 3) and p["radius_m"].shape == (n,)
    want = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r in rows])
    np.testing.assert_allclose(p["x_m"], want, rtol=1e-11, atol=1e-15)  # the export prints 12 digits
    np.testing.assert_allclose(p["radius_m"], [float(r["radius"]) for r in rows], rtol=1e-11)
    assert all(r["material"] == "silica" for r in rows) and np.all(p["material"] == 0)
    assert np.all(p["cluster"] == 0)  # one grain
    # the grain settles under gravity: every fragment has come down since it was placed
    assert np.all(p["v_m_per_s"][:, 2] < 0.1)


def test_step_time_and_case(run):
    out, ck, _ = run
    c = emdem.read_checkpoint(ck)
    assert ck.endswith(f"checkpoint_{c.step:09d}.bin")
    assert c.time_s == pytest.approx(c.step * c.dt_s, rel=1e-12)
    s = emdem.read_series(os.path.join(out, "series.csv"))
    assert c.step == int(s["step"][-1])
    assert "fragment_diameter" in c.case_text
    assert len(c.walls) == 1 and c.walls[0]["motion"]["servo"] is False
    assert c.skin_m > 0


def test_bonds_and_contact_lists_fit_together(run):
    _, ck, _ = run
    c = emdem.read_checkpoint(ck)
    ids = set(c.particles["id"].tolist())
    b = c.bonds
    assert len(b["a"]) > 30 and set(b["a"].tolist()) <= ids and set(b["b"].tolist()) <= ids
    assert np.all(b["broken"] == 0)  # bonds of 1e8 Pa do not break under the grain's weight
    assert b["shear_force_N"].shape == (len(b["a"]), 3)
    n = len(c.particles["id"])
    pr, wc = c.pairs, c.wall_contacts
    assert len(pr["row"]) == n + 1 and pr["row"][-1] == len(pr["j"]) == len(pr["spring_m"])
    assert np.all(pr["j"] < n)
    assert len(wc["row"]) == n + 1 and wc["row"][-1] == len(wc["wall"]) > 0  # fragments near the plate
    assert np.all(wc["triangle"] == -1)  # an analytic wall


def test_damaged_checkpoint_is_refused(run, tmp_path):
    _, ck, _ = run
    data = bytearray(open(ck, "rb").read())
    data[len(data) // 2] ^= 0x10
    bad = tmp_path / "bad.bin"
    bad.write_bytes(bytes(data))
    with pytest.raises(ValueError, match="checksum"):
        emdem.read_checkpoint(str(bad))
    (tmp_path / "short.bin").write_bytes(bytes(data[:-3]))
    with pytest.raises(ValueError, match="truncated"):
        emdem.read_checkpoint(str(tmp_path / "short.bin"))
    (tmp_path / "text.bin").write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="not an emdem checkpoint"):
        emdem.read_checkpoint(str(tmp_path / "text.bin"))
