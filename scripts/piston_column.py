"""The centre line of benchmarks/coining_piston.sh's column at the last
output: for the five nodes under the piston, the gap to the node above
over its referential spacing (the compression that the positions say)
against J = det F at the node (what the scheme evolves).

    /usr/bin/python3 scripts/piston_column.py RUNDIR
"""
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from read_vtu import read_vtu  # noqa: E402

run = sys.argv[1]
d = read_vtu(sorted(glob.glob(os.path.join(run, "solution_*.000.vtu")))[-1])
x = d["Points"]
chi = x - d["displacement"]
line = np.where((np.abs(chi[:, 0] - 0.000625) < 1e-9) &
                (np.abs(chi[:, 2] - 0.0003125) < 1e-9))[0]
line = line[np.argsort(-chi[line, 1])][:6]
print("  t = %.0f us, centre line from the piston down:" % (1e6 * d["TIME"][0]))
for k in range(1, len(line)):
    a, b = line[k - 1], line[k]
    gap = (x[a, 1] - x[b, 1]) / (chi[a, 1] - chi[b, 1])
    print("    chi_y = %.4f mm: gap / spacing = %.3f, J = %.3f, v_y = %.2f m/s"
          % (1e3 * chi[b, 1], gap, d["J"][b], d["velocity"][b][1]))
