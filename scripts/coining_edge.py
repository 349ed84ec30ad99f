"""What happens at the coining tool's edge (doc/ale_plasticity.md,
"Coining"), from the outputs of a coining run:

    /usr/bin/python3 scripts/coining_edge.py RUNDIR [OUT.csv]

For each output time: the punch face y = 0.01 - V_0 t (V_0 = 10 m/s, width
0.01 m); the nodes whose current position lies inside the punch {x < 0.01,
y > face + 1 um}, split into the tool's own nodes (top face, material point
Psi_x <= 0.01), free top-face nodes and interior nodes, and how far above
the face each kind gets; the largest equivalent plastic strain and the
referential position of its node; the largest Psi_y - 0.01 (a material
point outside the workpiece, > 0); and the state of the node one spacing
below the top face next to the edge, chi = [9.375, 9.6875, 0.3125] mm at
M1. The outputs hold x, u = x - Psi and Psi - chi (ALE) per node. The
tool's speed and width are those of prm/coining.prm (10 m/s, 0.01 m).
"""
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from read_vtu import read_vtu  # noqa: E402

run = sys.argv[1]
out = sys.argv[2] if len(sys.argv) > 2 else None
V0, W, LY = 10., 0.01, 0.01
rows = []
head = ("t_us,face_y_mm,inside_tool_nodes,inside_free_top_nodes,"
        "inside_interior_nodes,tool_above_face_um,interior_above_face_um,"
        "max_eps_p,max_eps_p_chi_x_mm,max_eps_p_chi_y_mm,max_psi_y_over_um,"
        "edge_node_eps_p,edge_node_psi_y_mm,edge_node_J,edge_node_J_psi")
def read_all(stem):
    """Every rank's piece of one output (stem.000.vtu, stem.001.vtu, ...)."""
    parts = [read_vtu(p) for p in sorted(glob.glob(stem + ".*.vtu"))]
    d = {}
    for k in parts[0]:
        if k in ("TIME", "CYCLE"):
            d[k] = parts[0][k]
        elif k in ("connectivity", "offsets", "types"):
            continue
        else:
            d[k] = np.concatenate([p[k] for p in parts])
    return d


for fn in sorted(glob.glob(os.path.join(run, "solution_*.000.vtu"))):
    d = read_all(fn[:-len(".000.vtu")])
    t = d["TIME"][0]
    x = d["Points"]
    psi = x - d["displacement"]
    chi = psi - d.get("material_displacement", 0. * x)
    face = LY - V0 * t
    # the outputs are Float32: positions carry errors of ~1e-9 m, so the
    # tests use 1e-7 m (far below the spacing), and values below ~1 nm
    # (max_psi_y_over_um < 0.001) are noise
    inside = (x[:, 0] < W) & (x[:, 1] > face + 1e-6)
    top = np.abs(chi[:, 1] - LY) < 1e-7
    tool = top & (psi[:, 0] <= W + 1e-7)
    free = top & ~tool
    above = lambda m: 1e6 * max([0.] + list(x[inside & m, 1] - face))
    e = d["plastic_strain"]
    j = int(np.argmax(e))
    k = int(np.argmin(np.sum((chi - np.array([9.375e-3, 9.6875e-3,
                                               0.3125e-3]))**2, axis=1)))
    jp = d["J_Psi"][k] if "J_Psi" in d else 1.
    rows.append("%.2f,%.4f,%d,%d,%d,%.3g,%.3g,%.3f,%.4f,%.4f,%.3g,%.3f,%.4f,%.4f,%.4f" % (
        1e6 * t, 1e3 * face, (inside & tool).sum(), (inside & free).sum(),
        (inside & ~top).sum(), above(tool), above(~top), e[j],
        1e3 * chi[j, 0], 1e3 * chi[j, 1], 1e6 * (psi[:, 1].max() - LY), e[k],
        1e3 * psi[k, 1], d["J"][k], jp))
text = head + "\n" + "\n".join(rows) + "\n"
print(text, end="")
if out:
    open(out, "w").write(text)
