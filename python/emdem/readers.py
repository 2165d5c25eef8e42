"""Readers of emdem's output files into NumPy arrays (no copies beyond the decode)."""
import csv
import glob
import gzip
import os
import re
import struct
import xml.etree.ElementTree as ET
import zlib

import numpy as np


class Series(dict):
    """The columns of a series.csv by name (time_s, resistance_ohm, ...), each a float array.
    'inf' (an open circuit's resistance) and 'nan' (a value not defined on that row) read as
    such. `names` keeps the file's column order."""

    def __init__(self, names, columns):
        super().__init__(zip(names, columns))
        self.names = list(names)

    @property
    def rows(self):
        return len(next(iter(self.values()))) if self else 0

    def where(self, mask):
        """The rows where mask holds, as a new Series."""
        return Series(self.names, [self[n][mask] for n in self.names])


def open_series(path):
    """A series.csv opened as text; where path is missing but path.gz (a kept run, emdem.kept) is
    there, that one, decompressed."""
    if not os.path.exists(path) and os.path.exists(path + ".gz"):
        return gzip.open(path + ".gz", "rt", newline="")
    return open(path, newline="")


def read_series(path):
    """series.csv as a Series (open_series: a kept run's series.csv.gz too). A row is written
    whole or not at all, so every row is complete."""
    with open_series(path) as f:
        reader = csv.reader(f)
        names = next(reader)
        data = [row for row in reader if len(row) == len(names)]
    if not data:
        return Series(names, [np.zeros(0) for _ in names])
    table = np.array(data, dtype=float)
    return Series(names, [table[:, k].copy() for k in range(len(names))])


def read_summary(path):
    """A sweep's summary.csv: one dict per member; numbers as floats, other fields as text,
    empty fields (nothing finished yet) as None."""
    out = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            rec = {}
            for k, v in row.items():
                if v == "":
                    rec[k] = None
                    continue
                try:
                    rec[k] = float(v)
                except ValueError:
                    rec[k] = v
            out.append(rec)
    return out


def summary_members(path):
    """A sweep's summary.csv as read_summary reads it, by member name."""
    return {r["member"]: r for r in read_summary(path)}


_DTYPES = {"Float32": "<f4", "Float64": "<f8", "Int32": "<i4", "Int64": "<i8", "UInt8": "u1",
           "UInt32": "<u4", "UInt64": "<u8", "Int8": "i1"}


def _decode_appended(blob, offset, header, compressed):
    """One array of an appended block: raw (a length then the bytes) or zlib (VTK's block table)."""
    hsize = 8 if header == "UInt64" else 4
    fmt = "<Q" if hsize == 8 else "<I"
    at = offset
    if not compressed:
        (n,) = struct.unpack_from(fmt, blob, at)
        return blob[at + hsize: at + hsize + n]
    (nblocks,) = struct.unpack_from(fmt, blob, at)
    sizes = struct.unpack_from("<" + fmt[1] * (nblocks + 2), blob, at + hsize)
    comp = sizes[2:]
    at += hsize * (3 + nblocks)
    parts = []
    for c in comp:
        parts.append(zlib.decompress(blob[at: at + c]))
        at += c
    return b"".join(parts)


def read_vtp(path):
    """A PolyData snapshot (.vtp, ascii or appended binary, compressed or not) as a dict of
    arrays: 'points' (n x 3), each point- and cell-data array by its name (n or n x k), and
    'lines' (m x 2 point indices) where the file has line cells."""
    raw = open(path, "rb").read()
    cut = raw.find(b"<AppendedData")
    if cut >= 0:
        start = raw.index(b"_", cut) + 1
        end = raw.rfind(b"</AppendedData>")
        blob = raw[start:end]  # every array's length is in its own header: trailing bytes are never read
        xml_text = raw[:cut] + b"<AppendedData/></VTKFile>"
    else:
        blob = b""
        xml_text = raw
    root = ET.fromstring(xml_text)
    header = root.get("header_type", "UInt32")
    compressed = root.get("compressor") is not None

    def array(el):
        dtype = np.dtype(_DTYPES[el.get("type")])
        k = int(el.get("NumberOfComponents", "1"))
        if el.get("format") == "appended":
            data = _decode_appended(blob, int(el.get("offset")), header, compressed)
            a = np.frombuffer(data, dtype=dtype)
        else:
            a = np.array((el.text or "").split(), dtype=dtype)
        return a.reshape(-1, k) if k > 1 else a

    out = {}
    piece = root.find("PolyData/Piece")
    if piece is None:
        raise ValueError(f"{path}: not a PolyData file")
    pts = piece.find("Points/DataArray")
    out["points"] = array(pts) if pts is not None else np.zeros((0, 3))
    for group in ("PointData", "CellData"):
        g = piece.find(group)
        if g is None:
            continue
        for el in g.findall("DataArray"):
            out[el.get("Name")] = array(el)
    lines = piece.find("Lines")
    if lines is not None:
        conn = {el.get("Name"): array(el) for el in lines.findall("DataArray")}
        if "connectivity" in conn:
            out["lines"] = conn["connectivity"].reshape(-1, 2)
    return out


def read_pvd(path):
    """A .pvd collection: (time, path of the snapshot) pairs in time order."""
    root = ET.parse(path).getroot()
    here = os.path.dirname(path)
    items = [(float(d.get("timestep")), os.path.join(here, d.get("file"))) for d in root.iter("DataSet")]
    return sorted(items)


def _scan_run_log(folder):
    """What folder/log.txt (a run's output, as a sweep member keeps it) says about the run, read
    once: the seconds and stepping seconds of its last `done:` line with steps, or of the `whole
    run:` line after it (a resume whose folder's run_time.csv held the earlier parts' time); the
    threads of that `done:` line; and whether a progress line's step fell below the one before (a
    resume). A resume that found its run at its end ("done: 0 steps") and its lines are passed
    over. None where the log is absent."""
    path = os.path.join(folder, "log.txt")
    if not os.path.exists(path):
        return None
    r = {"total": None, "stepping": None, "threads": None, "resumed": False, "whole": False}
    skip, last = False, -1
    for line in open(path):
        m = re.match(r"step (\d+)/", line)
        if m:
            r["resumed"] |= int(m.group(1)) < last
            last = int(m.group(1))
        elif line.startswith("done: 0 steps"):  # no work, no time
            skip = True
        elif line.startswith("done:"):
            t = re.search(r" s on (\d+) thread", line)
            r.update(total=float(line.split(" in ")[1].split(" s")[0]), stepping=None, whole=False,
                     threads=int(t.group(1)) if t else None)
            skip = False
        elif line.startswith("stepping:") and not skip:
            r["stepping"] = float(line.split()[1])
        elif line.startswith("whole run:") and not skip:  # "whole run: W s over P parts (stepping S s)"
            r.update(total=float(line.split()[2]), stepping=float(line.split("(stepping ")[1].split(" s")[0]), whole=True)
    return r


def read_run_log(folder):
    """(seconds of the run, seconds of its outputs: network solves, snapshots and checkpoints)
    from folder/log.txt: the last `done:` and `stepping:` lines, or the `whole run:` line after
    them where a resumed run's folder kept the earlier parts' time; a resume that found the run
    at its end, "done: 0 steps", is passed over. None where the log lacks the lines or the file."""
    r = _scan_run_log(folder)
    if r is None or r["total"] is None:
        return None, None
    return r["total"], (r["total"] - r["stepping"] if r["stepping"] is not None else None)


def read_run_threads(folder):
    """The threads the last (re)start of folder/log.txt ran on, from its `done:` line ("... s on 2
    threads (..."); None where the log lacks it (logs written before the line said so)."""
    r = _scan_run_log(folder)
    return r["threads"] if r else None


def run_log_resumed(folder):
    """True when folder/log.txt shows the run was stopped and resumed from a checkpoint (a
    progress line's step below the one before it) and its last `done:` line has no `whole run:`
    line after it (no run_time.csv row for the checkpoint it resumed from): read_run_log's seconds
    are then those of the last part only, not the run's."""
    r = _scan_run_log(folder)
    return bool(r) and r["resumed"] and not r["whole"]


def latest_checkpoint(folder):
    """The checkpoint_*.bin of the highest step in folder, or None."""
    best, step = None, -1
    for p in glob.glob(os.path.join(folder, "checkpoint_*.bin")):
        m = re.search(r"checkpoint_(\d+)\.bin$", p)
        if m and int(m.group(1)) > step:
            best, step = p, int(m.group(1))
    return best


_LENGTH_UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6}


def _length(value, where):
    """A case file's length (a number in m, or text "2.01 mm") in m."""
    if isinstance(value, (int, float)):
        return float(value)
    m = re.fullmatch(r"\s*([-+0-9.eE]+)\s*([a-z]*)\s*", str(value))
    if not m or m.group(2) not in _LENGTH_UNITS:
        raise ValueError(f"{where}: '{value}' is not a length in m, cm, mm or um")
    return float(m.group(1)) * _LENGTH_UNITS[m.group(2) or "m"]


def _run_case_text(folder):
    """The text of the case the run in folder ran."""
    path = os.path.join(folder, "case.toml")
    if os.path.exists(path):
        with open(path) as f:
            return f.read()
    ck = latest_checkpoint(folder)
    if ck is None:
        raise ValueError(f"{folder}: no case.toml and no checkpoint holding the run's case")
    from .checkpoint import read_checkpoint
    return read_checkpoint(ck).case_text


def wall_gap(folder, upper, lower):
    """The distance along z (m) between walls `upper` and `lower` of the run in folder, at every
    row of its series: the walls' places in the run's case.toml (a plane's point, an annulus'
    centre) plus their displacement columns (NAME_dz_m). For plates facing each other across z,
    such as the HPT specimens or a piston over its base. The case is the folder's case.toml (a
    sweep member's) or, for a run of `emdem run`, the one its latest checkpoint holds."""
    import tomllib
    walls = {w.get("name"): w for w in tomllib.loads(_run_case_text(folder)).get("walls", [])}
    s = read_series(os.path.join(folder, "series.csv"))
    z = {}
    for name in (upper, lower):
        if name not in walls:
            raise ValueError(f"{folder}: its case has no wall '{name}' (its walls: {', '.join(map(str, walls))})")
        place = walls[name].get("center", walls[name].get("point"))
        if place is None:
            raise ValueError(f"{folder}: its case's wall '{name}' has neither point nor center")
        z[name] = _length(place[2], f"{folder}: its case's wall '{name}'") + s[f"{name}_dz_m"]
    return z[upper] - z[lower]
