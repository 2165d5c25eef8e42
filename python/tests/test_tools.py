"""The docs' generators where they state a result in words: tools/heatmap.py's lines on where the
10 ohm of a track circuit falls, on a grid whose crossing is known by construction (resistance
proportional to resistivity over fraction, as for parallel bridges of one resistivity); and
tools/plot_triaxial.py drawing a run from what it kept of it in results/ as it drew the run."""
import os
import re
import shutil
import subprocess
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
heatmap = pytest.importorskip("heatmap")


def grid_of(k):
    """R = k rho / (fraction / 5 %) for the 5, 10 and 30 % members at every resistivity of the map."""
    percent = {"m5": 5, "m10": 10, "m30": 30}
    return {(m, rho): k * rho / (p / 5) for m, p in percent.items() for rho in heatmap.RESISTIVITIES}, percent


def test_threshold_lines_name_the_largest_and_the_crossing():
    grid, percent = grid_of(2000.0)  # 5 %: 2 ohm at 1e-3 ohm m, 20 ohm at 1e-2 ohm m
    lines = heatmap.threshold_lines(grid, ["m30", "m5", "m10"], percent, lambda v: f"{v:.3g}")
    # the largest at Table 4.7's resistivities is the 5 % member at its largest, 4.31e-5 ohm m
    assert lines[0] == ("- Every Product D mixture of Table 4.6 at every resistivity of Table 4.7 stays below "
                        "0.0862 ohm (the largest: 5 % at 4.31e-5 ohm m), far below 10 ohm.")
    assert lines[1] == ("- In emdem the 10 ohm contour lies between 0 and 5 % Product D below about 1e-3 ohm m: "
                        "5 % reaches 2 ohm at 1e-3 ohm m and 20 ohm at 1e-2 ohm m.")


def test_threshold_lines_without_a_crossing():
    grid, percent = grid_of(1.0)  # never reaches 10 ohm on the map
    lines = heatmap.threshold_lines(grid, ["m5", "m10"], percent, lambda v: f"{v:.3g}")
    assert len(lines) == 1 and lines[0].endswith("far below 10 ohm.")
    grid, percent = grid_of(1e6)  # above 1 ohm at Table 4.7's largest: not "far below"
    lines = heatmap.threshold_lines(grid, ["m5"], percent, lambda v: f"{v:.3g}")
    assert lines[0].endswith("(the largest: 5 % at 4.31e-5 ohm m).")


def test_rho_text():
    assert [heatmap.rho_text(r) for r in (4.31e-5, 1e-2, 1.66e-8, 1.0)] == ["4.31e-5", "1e-2", "1.66e-8", "1e0"]


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def tiny_triaxial():
    """The shipped Iso case with 100 spheres in a cell of the same gas density, sheared at 5 /s."""
    text = open(os.path.join(ROOT, "cases", "triaxial_iso.toml")).read()
    for a, b in (("count = 3000", "count = 100"), ('"33 mm"', '"10.6 mm"'), ('"-0.5 1/s"', '"-5 1/s"'),
                 ('max_rate = "2 1/s"', 'max_rate = "20 1/s"'), ('vtk_interval = "50 ms"', 'vtk_interval = "1 s"'),
                 ('checkpoint_interval = "50 ms"', 'checkpoint_interval = "1 s"')):
        assert a in text, a
        text = text.replace(a, b)
    return text


def blanked(text):
    """text with every generated block emptied (docs_blocks' markers kept)."""
    return re.sub(r"(<!-- generated:([\w-]+) -->).*?(<!-- /generated:\2 -->)", r"\1\n\3", text, flags=re.S)


def drawn_twice(tmp_path, tool, doc, args=(), positional=False, blank=False):
    """The tool run on tmp_path/out (its blocks written into a copy of docs/DOC), then again with
    out/ gone and the copy back to the shipped text: (the first doc, the second, the shipped).
    positional: the tool takes OUT and DOCS as its first arguments; blank: the copy's blocks are
    emptied first (for runs the shipped blocks were drawn from)."""
    md = tmp_path / doc
    shipped = open(os.path.join(ROOT, "docs", doc)).read()  # its blocks from other runs
    if blank:
        shipped = blanked(shipped)
    md.write_text(shipped)
    out, docs = str(tmp_path / "out"), str(tmp_path / "docs")
    cmd = [sys.executable, os.path.join(ROOT, "tools", tool), *([out, docs] if positional else ["--out", out, "--docs", docs]),
           "--results", str(tmp_path / "results"), *args]
    subprocess.run(cmd, check=True, capture_output=True)
    first = md.read_text()
    shutil.rmtree(tmp_path / "out")
    md.write_text(shipped)
    subprocess.run(cmd, check=True, capture_output=True)
    return first, md.read_text(), shipped


def test_plot_triaxial_draws_a_kept_run_as_it_drew_the_run(tmp_path, emdem_tools):
    # a finished shear is kept in RESULTS; with out/ gone the tool regenerates the same blocks from it
    _, run_case = emdem_tools
    run = run_case(tmp_path, "Iso", tiny_triaxial())
    (tmp_path / "out" / "samples").mkdir(parents=True)
    run.rename(tmp_path / "out" / "samples" / "Iso")
    first, again, shipped = drawn_twice(tmp_path, "plot_triaxial.py", "triaxial.md")
    kept = tmp_path / "results" / "samples" / "Iso"
    assert (kept / "series.csv.gz").exists() and (kept / "derived.json").exists()
    assert "| Iso | emdem (p' = " in first and "- Iso ([figure]" in first  # the table row and the roses' line
    assert again == first != shipped


# the HPT-with-current sweeps' members with few grains and a short turn
TINY_HPT = """[sweep]
base = "{base}"
jobs = 1
columns = ["resistance_ohm", "open_circuit", "cot", "particles", "conducting_particles"]
window_column = "stage"
window_from = 2
set = {{ "stages[2].until" = {{ column = "sweep_m", at_least = 2.5e-5 }} }}

[[sweep.families]]
name = "m"
key = "clusters[1].count"
members = [{members}]
"""


def tiny_hpt_sweep(tmp_path, emdem_cli, name, members):
    sweep = tmp_path / f"{name}.toml"
    sweep.write_text(TINY_HPT.format(base=os.path.join(ROOT, "cases", "hpt_electric.toml"), members=members))
    emdem_cli("sweep", sweep, "--out", tmp_path / "out" / name)


def test_plot_electroactivity_draws_kept_members_as_it_drew_them(tmp_path, emdem_tools):
    # kept with what the tool derives from their checkpoints and snapshots (the heat map's solves,
    # the re-solve at Table 4.4's resistivity, the grains that meet), then drawn from results/ alone
    tiny_hpt_sweep(tmp_path, emdem_tools[0], "full_size",
                   '{ name = "D-full", value = 3, set = { "clusters[0].count" = 0 } }, '
                   '{ name = "b1-full", value = 2, set = { "clusters[0].count" = 1 } }')
    first, again, shipped = drawn_twice(tmp_path, "plot_electroactivity.py", "hpt-electric.md")
    assert "| b1-full | 5 % Product D |" in first and "- b1-full: " in first and "| 100 % |" in first
    assert again == first != shipped


def test_plot_hpt_electric_draws_kept_members_as_it_drew_them(tmp_path, emdem_tools):
    # the reduced mixtures, with the saved states re-solved at Table 4.4's resistivity (b6)
    tiny_hpt_sweep(tmp_path, emdem_tools[0], "mixtures",
                   '{ name = "b0", value = 0, set = { "clusters[0].count" = 1 } }, '
                   '{ name = "b1", value = 2, set = { "clusters[0].count" = 1 } }, '
                   '{ name = "b6", value = 3, set = { "clusters[0].count" = 0 } }')
    first, again, shipped = drawn_twice(tmp_path, "plot_hpt_electric.py", "hpt-electric.md",
                                        ("--emdem", os.environ.get("EMDEM_BIN", os.path.join(ROOT, "build", "emdem"))))
    assert "| b6 | 100 % Product D | finished |" in first and "- Product D (180 grains): final resistance" in first
    assert again == first != shipped


def test_plot_hpt_draws_kept_members_as_it_drew_them(tmp_path, emdem_tools):
    # a Table 3.2 member of two grains turned through 0.01 mm: its row, the claims and the
    # overlaps of its last snapshot, drawn again from results/ alone
    sweep = tmp_path / "table_3_2.toml"
    sweep.write_text(f"""[sweep]
base = "{os.path.join(ROOT, "cases", "hpt_c2.toml")}"
columns = ["cot", "fragments_in_bin", "erf_avg_m", "broken_bonds", "inertial_number", "normal_force_N", "particles"]
window_column = "sweep_m"
window_from = 1e-6
set = {{ "stages[2].walls[0].angular_velocity" = "100 deg/s", "stages[2].until" = {{ column = "sweep_m", at_least = 1e-5 }}, "output.series_interval" = "10 us" }}

[[sweep.families]]
name = "d"
key = "clusters[0].count"
members = [{{ name = "d.2", value = 2, thesis = {{ cot = 0.21, erf_avg_m = 0.00711 }} }}]
""")
    emdem_tools[0]("sweep", sweep, "--out", tmp_path / "out" / "table_3_2")
    # the speed check with one member, and as its reference (the shipped case hpt_c2 run alone)
    # d.2's run, which is that case with two grains turned as fast and as short
    (tmp_path / "speed_check.toml").write_text(f"""[sweep]
base = "{os.path.join(ROOT, "cases", "hpt_c2.toml")}"
columns = ["cot", "fragments_in_bin", "erf_avg_m", "broken_bonds", "inertial_number", "normal_force_N", "particles"]
window_column = "sweep_m"
window_from = 1e-6
set = {{ "clusters[0].count" = 2, "stages[2].until" = {{ column = "sweep_m", at_least = 1e-5 }}, "output.series_interval" = "10 us" }}

[[sweep.families]]
name = "speed"
key = "stages[2].walls[0].angular_velocity"
members = [{{ name = "c.2-100", value = "100 deg/s" }}]
""")
    emdem_tools[0]("sweep", tmp_path / "speed_check.toml", "--out", tmp_path / "out" / "speed_check")
    shutil.copytree(tmp_path / "out" / "table_3_2" / "d.2", tmp_path / "out" / "hpt_c2")
    first, again, shipped = drawn_twice(tmp_path, "plot_hpt.py", "hpt.md", positional=True)
    assert "| d.2 | 2 | d.2 |" in first and "over the 1 finished runs of Table 3.2" in first
    assert "The thesis' own speed, cases/hpt_c2.toml at 1 deg/s: CoT at 0.4 mm" in first
    assert (tmp_path / "results" / "hpt_c2" / "derived.json").exists()
    assert again == first != shipped


def test_plot_rigs_draws_kept_case_runs_as_it_drew_them(tmp_path, emdem_tools):
    # rigs 1-3 run as shipped (seconds): kept in results/<case>/ with the bead chain's potential
    # at the snapshot nearest 100 N, then drawn from there alone
    emdem_cli, _ = emdem_tools
    for case in ("rig_single_particle", "rig_particle_pair", "rig_bead_chain"):
        emdem_cli("run", os.path.join(ROOT, "cases", case + ".toml"), "--out", tmp_path / "out" / case,
                  "--threads", 1, "--quiet")
    first, again, shipped = drawn_twice(tmp_path, "plot_rigs.py", "rigs.md", positional=True, blank=True)
    assert "| `rig_bead_chain` | " in first and "N and 1e-4 A the potential falls from" in first
    assert (tmp_path / "results" / "rig_bead_chain" / "derived.json").exists()
    assert again == first != shipped
