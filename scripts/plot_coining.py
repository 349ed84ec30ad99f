#!/usr/bin/env python3
"""The coining probe of Fig. 26, ALE against total Lagrangian, from the
VTU series of two runs (single rank):

    plot_coining.py ALE_DIR TL_DIR OUT_STEM [X Y Z]

The probe is the particle whose referential position is nearest
X = [0.0125, 0.01, 0.0003125] (or X Y Z given). Total Lagrangian: its
displacement phi - X. ALE: the displacement of the ALE particle (the node),
Phi - chi, and that of the material point at the node, Phi - Psi (the
monitors' probe_coin_u*); both are written. Also the number of particles
whose current x lies under the punch (x <= 0.01). Writes OUT_STEM.csv,
OUT_STEM.png and OUT_STEM_snapshots.png (the particles of the face z = 0 at
their current positions coloured by the equivalent plastic strain: both
runs at the last time the total Lagrangian one reached, and the ALE run at
its last output).
"""
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from read_vtu import read_vtu  # noqa: E402

ale_dir, tl_dir, stem = sys.argv[1:4]
X0 = np.array([float(v) for v in sys.argv[4:7]]) if len(sys.argv) > 6 else np.array([0.0125, 0.01, 0.0003125])


def series(d):
    pvd = open(os.path.join(d, "solution.pvd")).read()
    out = []
    for t, f in re.findall(r'timestep="([^"]*)"[^>]*file="([^"]*)"', pvd):
        piece = os.path.join(d, f.replace(".pvtu", ".000.vtu"))
        if os.path.exists(piece):
            out.append((float(t), piece))
    return out


def history(d):
    rows, probe = [], None
    for t, f in series(d):
        v = read_vtu(f)
        x = v["Points"]
        Psi = x - v["displacement"]  # the material point at the node
        md = v.get("material_displacement")
        chi = Psi - md if md is not None and md.ndim == 2 else Psi
        if probe is None:
            probe = int(np.argmin(np.linalg.norm(chi - X0, axis=1)))
        a = probe
        under = int((x[:, 0] <= 0.01).sum())
        rows.append([t, *(x[a, :2] - chi[a, :2]), *(x[a, :2] - Psi[a, :2]), under])
    return np.array(rows), probe


ale, pa = history(ale_dir)
tl, pt = history(tl_dir)
with open(stem + ".csv", "w") as f:
    f.write("method,time_s,node_ux_m,node_uy_m,material_point_ux_m,material_point_uy_m,nodes_under_punch\n")
    for name, h in (("ale", ale), ("tl", tl)):
        for r in h:
            f.write("%s,%.6e,%.6e,%.6e,%.6e,%.6e,%d\n" % (name, *r[:5], int(r[5])))
fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
for c, lab in ((0, "horizontal"), (1, "vertical")):
    ax[c].plot(1e6 * ale[:, 0], 1e3 * ale[:, 1 + c], "-", label="ALE particle (Phi - chi)")
    ax[c].plot(1e6 * ale[:, 0], 1e3 * ale[:, 3 + c], ":", label="ALE material point at it (Phi - Psi)")
    ax[c].plot(1e6 * tl[:, 0], 1e3 * tl[:, 1 + c], "--", label="TL")
    ax[c].set_xlabel("t [us]")
    ax[c].set_ylabel("%s displacement [mm]" % lab)
    ax[c].set_title("X = [%.4g, %.4g, %.4g] (Fig. 26)" % tuple(X0))
ax[2].plot(1e6 * ale[:, 0], ale[:, 5], "-", label="ALE")
ax[2].plot(1e6 * tl[:, 0], tl[:, 5], "--", label="TL")
ax[2].set_xlabel("t [us]")
ax[2].set_ylabel("particles with x <= 0.01 m")
ax[2].set_title("particles under the punch")
for a in ax:
    a.grid(alpha=0.3)
    a.legend(fontsize=7)
fig.tight_layout()
fig.savefig(stem + ".png", dpi=110)


def snapshot(ax, f, title):
    v = read_vtu(f)
    x = v["Points"]
    chi_z = (x - v["displacement"])[:, 2]
    md = v.get("material_displacement")
    if md is not None and md.ndim == 2:
        chi_z = chi_z - md[:, 2]
    s = np.abs(chi_z) < 1e-9
    sc = ax.scatter(1e3 * x[s, 0], 1e3 * x[s, 1], c=v["plastic_strain"][s], s=3, cmap="jet", vmin=0, vmax=3)
    ax.set_aspect("equal")
    ax.set_xlim(0, 32)
    ax.set_title("%s, t = %.0f us" % (title, 1e6 * v["TIME"][0]))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    return sc


sa, st = series(ale_dir), series(tl_dir)
t_tl = st[-1][0]
same = min(sa, key=lambda p: abs(p[0] - t_tl))
fig, ax = plt.subplots(3, 1, figsize=(9, 10))
snapshot(ax[0], st[-1][1], "TL")
snapshot(ax[1], same[1], "ALE")
sc = snapshot(ax[2], sa[-1][1], "ALE")
fig.colorbar(sc, ax=ax, label="equivalent plastic strain", shrink=0.6)
fig.savefig(stem + "_snapshots.png", dpi=110)
print("probe node ALE %d TL %d; last rows:" % (pa, pt))
print("ALE", ale[-1])
print("TL ", tl[-1])
