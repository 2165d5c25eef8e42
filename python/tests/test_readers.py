"""The readers against runs made here: a sphere in free fall (closed form z0 - g t^2 / 2 in its
snapshots), the same snapshot written as text and as compressed binary (the same numbers),
and the series' own bookkeeping (time = step x dt, kinetic energy m v^2 / 2 with v = g t)."""
import math
import os
import shutil

import emdem
import numpy as np
import pytest

from conftest import GLASS

CASE = """
[simulation]
name = "fall"
duration = "2 ms"
dt = "1e-6 s"
gravity = [0, 0, "-9.81 m/s^2"]
[domain]
min = ["-5 mm", "-5 mm", "-50 mm"]
max = ["5 mm", "5 mm", "5 mm"]
""" + GLASS + """[[particles]]
source = "list"
material = "glass"
radius = "1 mm"
positions = [[0, 0, 0]]
[output]
series_interval = "0.1 ms"
vtk_interval = "0.5 ms"
vtk_format = "{fmt}"
"""


@pytest.fixture(scope="module")
def runs(tmp_path_factory, emdem_tools):
    _, run_case = emdem_tools
    tmp = tmp_path_factory.mktemp("readers")
    return {fmt: run_case(tmp, fmt, CASE.format(fmt=fmt)) for fmt in ("binary", "ascii")}


def test_series_columns_and_closed_form(runs):
    s = emdem.read_series(str(runs["binary"] / "series.csv"))
    assert s.names[0] == "time_s" and "kinetic_energy_J" in s
    assert s.rows == 21
    np.testing.assert_allclose(s["time_s"], s["step"] * 1e-6, rtol=1e-9, atol=1e-15)
    m = 2500 * 4 / 3 * math.pi * 1e-9
    # velocity Verlet: v = g t exactly, so the kinetic energy is m (g t)^2 / 2
    np.testing.assert_allclose(s["kinetic_energy_J"], 0.5 * m * (9.81 * s["time_s"]) ** 2, rtol=1e-6, atol=1e-18)
    late = s.where(s["time_s"] > 1e-3)
    assert late.rows == 10 and np.all(late["time_s"] > 1e-3)


def test_snapshots_follow_free_fall(runs):
    snaps = emdem.read_pvd(str(runs["binary"] / "particles.pvd"))
    assert [round(t * 1e4) for t, _ in snaps] == [0, 5, 10, 15, 20]
    for t, path in snaps:
        v = emdem.read_vtp(path)
        assert v["points"].shape == (1, 3) and v["radius"].shape == (1,)
        # velocity Verlet is exact under constant acceleration: z = -g t^2 / 2 (Float32 in the file)
        assert v["points"][0, 2] == pytest.approx(-0.5 * 9.81 * t * t, rel=1e-6, abs=1e-12)
        assert v["velocity"][0, 2] == pytest.approx(-9.81 * t, rel=1e-6, abs=1e-12)
        assert v["radius"][0] == pytest.approx(1e-3, rel=1e-7)


def test_text_and_binary_snapshots_agree(runs):
    for (tb, pb), (ta, pa) in zip(emdem.read_pvd(str(runs["binary"] / "particles.pvd")),
                                  emdem.read_pvd(str(runs["ascii"] / "particles.pvd"))):
        assert tb == ta
        b, a = emdem.read_vtp(pb), emdem.read_vtp(pa)
        assert sorted(a) == sorted(b)
        for k in a:
            np.testing.assert_allclose(np.asarray(a[k], float), np.asarray(b[k], float), rtol=1e-6, atol=1e-30)


def test_latest_checkpoint_and_summary(runs, tmp_path):
    assert emdem.latest_checkpoint(str(runs["binary"])).endswith("checkpoint_000002000.bin")
    assert emdem.latest_checkpoint(str(tmp_path)) is None
    p = tmp_path / "summary.csv"
    p.write_text("family,member,rows,cot_mean,cot_final\nd,d.1,12,0.25,0.3\nd,d.2,0,,\n")
    rows = emdem.read_summary(str(p))
    assert rows[0] == {"family": "d", "member": "d.1", "rows": 12.0, "cot_mean": 0.25, "cot_final": 0.3}
    assert rows[1]["cot_mean"] is None
    assert emdem.summary_members(str(p))["d.1"] == rows[0]


def test_run_log(tmp_path):
    # the two lines emdem run prints at the end of a run, as a sweep member's log.txt holds them
    (tmp_path / "log.txt").write_text("step 100/100  t = 1 s\ndone: 100 steps in 12.5 s (8e+06 particle-steps/s)\n"
                                      "stepping: 12.0 s, outputs and checkpoints the rest\n")
    assert emdem.read_run_log(str(tmp_path)) == (12.5, 0.5)
    assert emdem.read_run_log(str(tmp_path / "absent")) == (None, None)
    # a resume that found the run at its end appends a run of no steps: the time is still the run's
    with open(tmp_path / "log.txt", "a") as f:
        f.write("done: 0 steps in 0.015 s (0 particle-steps/s)\nstepping: 0.000 s, outputs and checkpoints the rest\n")
    assert emdem.read_run_log(str(tmp_path)) == (12.5, 0.5)
    assert emdem.read_run_threads(str(tmp_path)) is None  # a log from before the done line named them
    (tmp_path / "log.txt").write_text("done: 100 steps in 12.5 s on 2 threads (8e+06 particle-steps/s)\n"
                                      "stepping: 12.0 s, outputs and checkpoints the rest\n"
                                      "done: 0 steps in 0.015 s on 1 thread (0 particle-steps/s)\n")
    assert emdem.read_run_log(str(tmp_path)) == (12.5, 0.5)
    assert emdem.read_run_threads(str(tmp_path)) == 2


def test_compressed_array_ending_in_a_newline_byte(tmp_path):
    """A compressed block whose last byte is a newline or a space (as often as 1 in 128) is read
    whole: the bytes of the appended block are not trimmed as if they were text."""
    import struct
    import zlib
    rng = np.random.default_rng(5)
    while True:
        values = rng.normal(size=12).astype("<f4")
        comp = zlib.compress(values.tobytes(), 1)
        if comp[-1:] in (b"\n", b" "):
            break
    head = struct.pack("<QQQQ", 1, 1 << 16, values.nbytes, len(comp))
    xml = ('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
           'header_type="UInt64" compressor="vtkZLibDataCompressor">\n <PolyData>\n  <Piece NumberOfPoints="4" '
           'NumberOfVerts="0" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="0">\n   <Points>\n    '
           '<DataArray type="Float32" NumberOfComponents="3" format="appended" offset="0"/>\n   </Points>\n'
           '  </Piece>\n </PolyData>\n  <AppendedData encoding="raw">\n   _').encode()
    path = tmp_path / "newline.vtp"
    path.write_bytes(xml + head + comp + b"\n  </AppendedData>\n</VTKFile>\n")
    got = emdem.read_vtp(str(path))["points"]
    assert np.array_equal(got.ravel(), values)


def test_run_log_resumed(tmp_path):
    log = tmp_path / "log.txt"
    log.write_text("emdem: a — 10 particles\nstep 1000/5000  t = 1 s\nstep 2000/5000  t = 2 s\n"
                   "done: 2000 steps in 3.5 s (1 particle-steps/s)\n")
    assert not emdem.run_log_resumed(str(tmp_path))
    log.write_text("emdem: a — 10 particles\nstep 1000/5000  t = 1 s\nstep 3000/5000  t = 3 s\n"
                   "step 2500/5000  t = 2.5 s\nstep 5000/5000  t = 5 s\ndone: 2500 steps in 3.5 s (1 particle-steps/s)\n")
    assert emdem.run_log_resumed(str(tmp_path))
    assert not emdem.run_log_resumed(str(tmp_path / "absent"))
    # a resume whose folder's run_time.csv held the earlier part's time: the whole run is known
    with open(log, "a") as f:
        f.write("stepping: 3.0 s, outputs and checkpoints the rest\nwhole run: 9.25 s over 2 parts (stepping 8.5 s)\n")
    assert not emdem.run_log_resumed(str(tmp_path))
    assert emdem.read_run_log(str(tmp_path)) == (9.25, 0.75)
    # ... and a later resume that found the run at its end does not replace it
    with open(log, "a") as f:
        f.write("done: 0 steps in 0.01 s on 1 thread (0 particle-steps/s)\nstepping: 0.000 s, outputs and checkpoints the rest\n"
                "whole run: 9.26 s over 3 parts (stepping 8.5 s)\n")
    assert emdem.read_run_log(str(tmp_path)) == (9.25, 0.75)


PLATES = """
[simulation]
name = "plates"
duration = "2 ms"
dt = "1e-6 s"
[domain]
min = ["-5 mm", "-5 mm", "-1 mm"]
max = ["5 mm", "5 mm", "12 mm"]
""" + GLASS + """[[particles]]
source = "list"
material = "glass"
radius = "1 mm"
positions = [[0, 0, "5 mm"]]
[[walls]]
name = "base"
type = "plane"
material = "glass"
point = [0, 0, 0]
normal = [0, 0, 1]
[[walls]]
name = "piston"
type = "annulus"
material = "glass"
center = [0, 0, "10 mm"]
normal = [0, 0, -1]
outer_radius = "4 mm"
motion = { type = "velocity", velocity = [0, 0, "-0.5 m/s"] }
[output]
series_interval = "0.1 ms"
"""


def test_wall_gap_of_a_piston_moving_at_constant_speed(tmp_path, emdem_tools):
    # the piston starts 10 mm above the base and comes down at 0.5 m/s, touching nothing
    _, run_case = emdem_tools
    out = run_case(tmp_path, "plates", PLATES)
    s = emdem.read_series(str(out / "series.csv"))
    gap = emdem.wall_gap(str(out), "piston", "base")  # the case from the run's checkpoint
    assert np.allclose(gap, 10e-3 - 0.5 * s["time_s"], rtol=0, atol=1e-12)
    (out / "case.toml").write_text(PLATES.replace('"10 mm"', '"12 mm"'))  # a sweep member's case.toml wins
    assert emdem.wall_gap(str(out), "piston", "base")[0] == pytest.approx(12e-3, abs=1e-12)
    with pytest.raises(ValueError, match="no wall 'lid'"):
        emdem.wall_gap(str(out), "lid", "base")


def test_a_kept_run_reads_back_as_its_rows(tmp_path):
    # stages 0, 1, 2 of 25, 7 and 12 rows, then a row the run was cut off in the middle of
    run = tmp_path / "out" / "Iso"
    run.mkdir(parents=True)
    stages = [0] * 25 + [1] * 7 + [2] * 12
    rows = [f"{k * 1e-4:.17g},{s},{math.sin(k) / 3:.17g}" for k, s in enumerate(stages)]
    (run / "series.csv").write_text("time_s,stage,q_over_p\n" + "\n".join(rows) + "\n0.0045,2")
    (run / "case.toml").write_text("[simulation]\n")
    kept = tmp_path / "results" / "samples" / "Iso"
    emdem.keep(str(run), str(kept), full_from_stage=2, every=10)
    assert not (kept / "series.csv").exists() and (kept / "case.toml").read_text() == "[simulation]\n"
    s = emdem.read_series(str(kept / "series.csv"))  # read from series.csv.gz
    # every row of stage 2; before it rows 0, 10, 20, 30 and each stage's first and last (24, 25, 31)
    want = [0, 10, 20, 24, 25, 30, 31] + list(range(32, 44))
    full = emdem.read_series(str(run / "series.csv"))
    for name in full.names:
        assert np.array_equal(s[name], full[name][want])  # the same numbers, to the last digit
    first = (kept / "series.csv.gz").read_bytes()
    emdem.keep(str(run), str(kept), full_from_stage=2, every=10)
    assert (kept / "series.csv.gz").read_bytes() == first  # kept again: the same bytes for git
    assert emdem.first_run([str(tmp_path / "out" / "Ver"), str(kept)]) == str(kept)
    assert emdem.first_run([str(run), str(kept)]) == str(run)
    assert emdem.first_run([str(tmp_path / "none")]) is None


def test_a_derived_value_is_kept_with_its_run(tmp_path):
    run, kept = tmp_path / "out" / "m", tmp_path / "results" / "m"
    run.mkdir(parents=True)
    calls = []

    def compute():
        calls.append(1)
        return {"r": [1.5, float("nan"), float("inf")]}
    assert emdem.derived(str(run), None, "x", compute)["r"][0] == 1.5  # a run not kept: nothing stored
    kept.mkdir(parents=True)
    emdem.derived(str(run), str(kept), "x", compute)
    got = emdem.derived(str(kept), str(kept), "x", compute)  # the kept run: read, not computed
    assert len(calls) == 2 and got["r"][0] == 1.5 and math.isnan(got["r"][1]) and math.isinf(got["r"][2])
    assert emdem.derived(str(kept), str(kept), "y", compute) is None
    (run / "series.csv").write_text("time_s,stage\n0,0\n")
    emdem.keep(str(run), str(kept))  # keeping the run again keeps what was derived from it
    assert emdem.derived(str(kept), str(kept), "x", compute)["r"][0] == 1.5


def test_sweep_members_are_kept_when_finished_and_read_back_without_out(tmp_path):
    out, results = tmp_path / "out", tmp_path / "results"
    (out / "fam" / "a1").mkdir(parents=True)
    (out / "fam" / "a2").mkdir(parents=True)
    (out / "fam" / "a1" / "series.csv").write_text("time_s,stage,resistance_ohm\n0,0,inf\n1e-4,1,2.5\n")
    (out / "fam" / "summary.csv").write_text("family,member,run,status,resistance_ohm_final\n"
                                             "f,a1,a1,finished,2.5\nf,a2,a2,running,\n")
    live = emdem.sweep_members(str(out), str(results), "fam")
    assert live["a1"]["folder"] == str(out / "fam" / "a1") and live["a1"]["kept"] == str(results / "fam" / "a1")
    assert live["a2"]["kept"] is None and not (results / "fam" / "a2").exists()  # not finished: not kept
    shutil.rmtree(out)
    gone = emdem.sweep_members(str(out), str(results), "fam")
    assert list(gone) == ["a1"] and gone["a1"]["folder"] == gone["a1"]["kept"] == str(results / "fam" / "a1")
    assert {k: v for k, v in gone["a1"].items() if k not in ("folder", "kept")} == \
        {k: v for k, v in live["a1"].items() if k not in ("folder", "kept")}
    s = emdem.read_series(os.path.join(gone["a1"]["folder"], "series.csv"))
    assert math.isinf(s["resistance_ohm"][0]) and s["resistance_ohm"][1] == 2.5
    # the summary still there but the member's folder removed: the kept run stands for it
    (out / "fam").mkdir(parents=True)
    (out / "fam" / "summary.csv").write_text("family,member,run,status,resistance_ohm_final\nf,a1,a1,finished,2.5\n")
    assert emdem.sweep_members(str(out), str(results), "fam")["a1"]["folder"] == str(results / "fam" / "a1")


def test_kept_members_come_in_the_summarys_order(tmp_path):
    out, results = tmp_path / "out", tmp_path / "results"
    for m in ("zeta", "alpha"):
        (out / "fam" / m).mkdir(parents=True)
        (out / "fam" / m / "series.csv").write_text("time_s,stage\n0,0\n")
    (out / "fam" / "summary.csv").write_text("family,member,run,status\nf,zeta,zeta,finished\nf,alpha,alpha,finished\n")
    assert list(emdem.sweep_members(str(out), str(results), "fam")) == ["zeta", "alpha"]
    shutil.rmtree(out)
    assert list(emdem.sweep_members(str(out), str(results), "fam")) == ["zeta", "alpha"]


def test_a_shipped_case_run_is_kept_once_it_reaches_its_end(tmp_path, emdem_tools):
    emdem_cli, _ = emdem_tools
    case = tmp_path / "fall.toml"
    case.write_text(CASE.format(fmt="binary"))
    out, results = tmp_path / "out", tmp_path / "results"
    run = out / "fall"
    emdem_cli("run", case, "--out", run, "--threads", 1, "--quiet", "--steps", 700)
    assert emdem.case_run(str(out), str(results), "fall") == (None, None)  # cut by --steps: not at its end
    assert not results.exists()
    ckpt = emdem.latest_checkpoint(str(run))
    emdem_cli("run", "--restart", ckpt, "--out", run, "--threads", 1, "--quiet")
    assert emdem.case_run(str(out), str(results), "fall") == (str(run), str(results / "fall"))
    whole = emdem.read_series(str(run / "series.csv"))
    assert whole["time_s"][-1] == pytest.approx(2e-3)
    shutil.rmtree(out)
    folder, kept = emdem.case_run(str(out), str(results), "fall")
    assert folder == kept == str(results / "fall")
    back = emdem.read_series(os.path.join(folder, "series.csv"))
    for name in whole.names:
        np.testing.assert_array_equal(back[name], whole[name])
    # a run begun again in the folder takes its end mark away until it too reaches the end
    emdem_cli("run", case, "--out", run, "--threads", 1, "--quiet", "--steps", 300)
    assert emdem.case_run(str(out), str(results), "fall")[0] == str(results / "fall")
