"""The emdem command line from Python: a saved state's network re-solved by `emdem network`."""
import os
import subprocess

_BUILT = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "build", "emdem")


def network(checkpoint, resistivities=None, binary=None):
    """(open_circuit, resistance_ohm) of the state in checkpoint, solved by `emdem network`, with
    the resistivities of the materials named in resistivities replaced ({"productD": 1e-7}, in
    ohm m; each must be one of the case's materials). binary: the emdem to run (default: this
    checkout's build/emdem). Raises subprocess.CalledProcessError where emdem refuses."""
    cmd = [binary or _BUILT, "network", checkpoint]
    for material, rho in (resistivities or {}).items():
        cmd += ["--resistivity", f"{material}={rho} ohm m"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    vals = dict(line.split(" = ", 1) for line in out.splitlines() if " = " in line)
    return vals["open_circuit"] == "true", float(vals["resistance_ohm"])
