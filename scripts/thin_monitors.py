"""Thin a monitors.csv for doc/results: keep its header, every k-th row
with k = max(1, rows // N), and the last row.

    /usr/bin/python3 scripts/thin_monitors.py monitors.csv OUT.csv [N=400]
"""
import sys

lines = open(sys.argv[1]).read().splitlines()
n = int(sys.argv[3]) if len(sys.argv) > 3 else 400
head, rows = lines[0], lines[1:]
k = max(1, len(rows) // n)
keep = rows[::k] + ([rows[-1]] if (len(rows) - 1) % k else [])
open(sys.argv[2], "w").write("\n".join([head] + keep) + "\n")
