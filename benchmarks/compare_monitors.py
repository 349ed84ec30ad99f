#!/usr/bin/env python3
"""Largest difference of every column of two monitors.csv files, relative
to the largest magnitude in the column of the first (doc/large_runs.md).

    benchmarks/compare_monitors.py A/monitors.csv B/monitors.csv
"""
import csv
import sys

a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
if len(a) != len(b):
    print(f"rows differ: {len(a)} vs {len(b)}")
    sys.exit(1)
worst = 0.0
for c in a[0]:
    x = [float(r[c]) for r in a]
    y = [float(r[c]) for r in b]
    m = max(abs(u) for u in x) or 1.0
    d = max(abs(u - v) for u, v in zip(x, y))
    print(f"{c.strip():35s} max|col| {m:10.3e}  max diff {d:9.2e}  rel {d / m:9.2e}")
