#!/usr/bin/python3
"""A sweep's summary as a table: each finished member's final value of a column beside the
thesis'. Run after: build/emdem sweep cases/hpt/mixtures.toml
Usage: /usr/bin/python3 python/examples/sweep_table.py out/mixtures resistance_ohm"""
import sys

sys.path.insert(0, "python")
import emdem  # noqa: E402

folder, column = sys.argv[1], sys.argv[2]
for r in emdem.read_summary(f"{folder}/summary.csv"):
    if r["status"] != "finished":
        print(f"{r['member']:>10}  {r['status']}")
        continue
    thesis = r.get(f"thesis_{column}")
    print(f"{r['member']:>10}  {r[column + '_final']:12.4g}" + (f"   thesis {thesis:.4g}" if thesis is not None else ""))
