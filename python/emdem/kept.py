"""Finished runs kept in the repository (results/). out/ is a work area that a fresh checkout does
not have, so the docs' tools keep, beside the figures they write, what a run's numbers come from:
its series (compressed, every row from a chosen stage on and the earlier rows thinned, each
stage's first and last row always kept), its case, log and small CSV records, and the values a
tool derives from the run's snapshots and checkpoints (derived.json), which are too large to
keep. A tool then reads the run from out/ when it is there and from results/ when it is not, and
a sweep that runs over several checkouts can still be drawn whole."""
import gzip
import json
import math
import os
import shutil

import numpy as np

from .readers import summary_members

SMALL_FILES = ("case.toml", "log.txt", "run_time.csv", "snapshots_at.csv")


def has_series(folder):
    """Whether folder holds a run's series (series.csv, or series.csv.gz as keep writes it)."""
    return any(os.path.exists(os.path.join(folder, n)) for n in ("series.csv", "series.csv.gz"))


def first_run(folders):
    """The first of folders that holds a series, or None."""
    return next((f for f in folders if has_series(f)), None)


def kept_rows(stage, full_from_stage, every):
    """The rows keep writes: all from stage full_from_stage on; before it every every-th row and
    each stage's first and last."""
    stage = np.asarray(stage)
    n = len(stage)
    keep = stage >= full_from_stage
    keep[::every] = True
    if n:
        change = np.flatnonzero(np.diff(stage) != 0)
        keep[change] = True
        keep[change + 1] = True
        keep[[0, n - 1]] = True
    return keep


def keep(run_folder, dest, full_from_stage=0, every=10):
    """Writes run_folder's series (rows as kept_rows chooses, each row's text as the run wrote it)
    to dest/series.csv.gz and copies its small files; dest is replaced only when all is written,
    and the values derived (derived.json) it held are kept."""
    with open(os.path.join(run_folder, "series.csv")) as f:
        header, *lines = f.read().splitlines()
    names = header.split(",")
    lines = [l for l in lines if l.count(",") == len(names) - 1]  # whole rows, as read_series takes
    k = names.index("stage") if "stage" in names else None
    stage = [float(l.split(",")[k]) for l in lines] if k is not None else np.zeros(len(lines))
    rows = kept_rows(stage, full_from_stage, every)
    tmp = dest.rstrip("/") + ".tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    # mtime 0: the same run kept twice gives the same bytes, so git sees no change
    with open(os.path.join(tmp, "series.csv.gz"), "wb") as raw, \
            gzip.GzipFile(fileobj=raw, mode="wb", mtime=0, filename="") as out:
        out.write(("\n".join([header] + [l for l, k in zip(lines, rows) if k]) + "\n").encode())
    for name in SMALL_FILES:
        if os.path.exists(os.path.join(run_folder, name)):
            shutil.copyfile(os.path.join(run_folder, name), os.path.join(tmp, name))
    if os.path.exists(os.path.join(dest, DERIVED)):
        shutil.copyfile(os.path.join(dest, DERIVED), os.path.join(tmp, DERIVED))
    if os.path.exists(dest):
        shutil.rmtree(dest)
    os.makedirs(os.path.dirname(os.path.abspath(dest)), exist_ok=True)
    os.replace(tmp, dest)


DERIVED = "derived.json"


def derived(folder, kept, name, compute):
    """A value a tool derives from a run's large files (snapshots, checkpoints): compute() where
    folder is the run's own folder, the value then stored in kept/derived.json under name (kept:
    the folder the run was kept in, None for a run not kept, which stores nothing); where folder
    is the kept one, the value stored there (None if none was). Values are JSON: numbers (NaN and
    inf too), text, lists and dicts of them."""
    if kept is None:
        return compute()
    path = os.path.join(kept, DERIVED)
    values = {}
    if os.path.exists(path):
        with open(path) as f:
            values = json.load(f)
    if os.path.abspath(folder) == os.path.abspath(kept):
        return values.get(name)
    value = compute()
    if os.path.isdir(kept):
        values[name] = value
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(values, f, indent=0, sort_keys=True)
        os.replace(tmp, path)
    return value


FINISHED = "finished"  # written by emdem into a run folder whose run reached its case's end


def case_run(out, results, case, full_from_stage=0, every=1):
    """(folder, kept) for a shipped case's run (`emdem run cases/CASE.toml`, outputs in OUT/CASE):
    OUT/CASE where its run reached its end there (emdem wrote its `finished` file), kept first in
    RESULTS/CASE (keep's full_from_stage and every); else RESULTS/CASE where a run was kept; else
    (None, None). kept is RESULTS/CASE, or None where nothing is kept."""
    folder, kept = os.path.join(out, case), os.path.join(results, case)
    if os.path.exists(os.path.join(folder, FINISHED)) and os.path.exists(os.path.join(folder, "series.csv")):
        keep(folder, kept, full_from_stage, every)
        return folder, kept
    if has_series(kept):
        return kept, kept
    return None, None


def sweep_members(out, results, sweep, series=True, full_from_stage=0, every=10):
    """A sweep's members by name, each its summary row (summary_members) with two more fields:
    'folder', the run's folder (OUT/SWEEP/RUN, or RESULTS/SWEEP/MEMBER for a kept member), and
    'kept', where the run is kept (None while it has not finished). A member finished in out/ is
    kept first, its summary row with it (and its series, unless series is False: a tool that reads
    only the summary keeps only that; full_from_stage and every as keep takes them); a kept member
    stands for one that out/ has not finished or whose folder is gone. The members come in the
    summary's order (a kept member keeps its place in it)."""
    summary = os.path.join(out, sweep, "summary.csv")
    rows, place = {}, {}
    for k, (m, row) in enumerate((summary_members(summary) if os.path.exists(summary) else {}).items()):
        folder, kept = os.path.join(out, sweep, row["run"] or m), None
        place[m] = k
        # a finished row whose run folder is gone (removed by hand) has nothing to keep
        if row["status"] == "finished" and (not series or os.path.exists(os.path.join(folder, "series.csv"))):
            kept = os.path.join(results, sweep, m)
            if series:
                keep(folder, kept, full_from_stage, every)
            else:
                os.makedirs(kept, exist_ok=True)
            derived(folder, kept, "summary", lambda: row)
            derived(folder, kept, "summary_place", lambda: k)
        rows[m] = dict(row, folder=folder, kept=kept)
    root = os.path.join(results, sweep)
    for m in sorted(os.listdir(root)) if os.path.isdir(root) else []:
        kept = os.path.join(root, m)
        row = derived(kept, kept, "summary", None)
        if row and (m not in rows or rows[m]["kept"] is None):
            rows[m] = dict(row, folder=kept, kept=kept)
            if m not in place:
                stored = derived(kept, kept, "summary_place", None)
                place[m] = stored if stored is not None else math.inf
    return dict(sorted(rows.items(), key=lambda mr: (place[mr[0]], mr[0])))
