"""Reads x2c's Parquet histories with pyarrow and checks them against the runs' CSV records.

Usage: check.py HISTORIES.parquet NAME=RECORD.csv ...
Every CSV column must be in the Parquet file with the same values, exactly, for that run's
rows (selected by its `name`), in the same order. Prints "parquet ok" and the counts.
"""
import csv
import sys

import pyarrow.parquet as pq

table = pq.read_table(sys.argv[1])
cols = table.column_names
assert cols[:2] == ["run", "name"], cols[:4]
data = table.to_pydict()
checked = 0
for arg in sys.argv[2:]:
    name, path = arg.split("=", 1)
    rows = [i for i, n in enumerate(data["name"]) if n == name]
    with open(path, newline="") as f:
        reader = csv.reader(line for line in f if not line.startswith("#"))
        header = next(reader)
        records = list(reader)
    assert len(rows) == len(records), f"{name}: {len(rows)} Parquet rows, {len(records)} CSV rows"
    runs = {data["run"][i] for i in rows}
    assert len(runs) == 1, f"{name}: rows of runs {runs}"
    for j, h in enumerate(header):
        assert h in cols, f"{name}: column {h} is not in the Parquet file"
        for i, rec in zip(rows, records):
            want = float(rec[j])
            got = data[h][i]
            assert got == want or (got != got and want != want), f"{name} {h} row {i}: {got} != {want}"
            checked += 1
print(f"parquet ok: {table.num_rows} rows, {len(cols)} columns, {checked} values checked against the CSV records")
