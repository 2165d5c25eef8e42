"""Shared by the Python tests: python/ on the path (the package under test), and the emdem
binary the reader tests run (EMDEM_BIN, as ctest sets it, else build/emdem)."""
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
EMDEM = os.environ.get("EMDEM_BIN", os.path.join(HERE, "..", "..", "build", "emdem"))

# the tests' material (thesis-independent) and its self-interaction, as case-file text
GLASS = """[[materials]]
name = "glass"
youngs_modulus = "63 GPa"
poisson_ratio = 0.23
density = "2500 kg/m^3"
[[interactions]]
materials = ["glass", "glass"]
restitution = 0.5
friction = 0.3
"""


def emdem_cli(*args):
    """emdem with these arguments; its output discarded, a failure raised."""
    subprocess.run([EMDEM, *map(str, args)], check=True, stdout=subprocess.DEVNULL)


def run_case(folder, name, text):
    """Writes the case `text` as folder/NAME.toml, runs it on one thread, returns its output folder."""
    case = folder / f"{name}.toml"
    case.write_text(text)
    out = folder / name
    emdem_cli("run", case, "--out", out, "--threads", 1, "--quiet")
    return out


@pytest.fixture(scope="session")
def emdem_tools():
    return emdem_cli, run_case
