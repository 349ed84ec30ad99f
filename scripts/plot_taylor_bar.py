#!/usr/bin/python3
"""Charts of the Taylor bar runs (benchmarks/taylor_bar.sh).

    plot_taylor_bar.py doc/results
Reads taylor_bar_M*.csv; writes taylor_bar_geometry.png (foot radius and
length against time, with the reference FE/FV values at 80 us) and
taylor_bar_energy.png (kinetic, elastic, plastic and numerical dissipation).
"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = sys.argv[1]
runs = sorted(glob.glob(os.path.join(out, "taylor_bar_M*.csv")))
fig, axs = plt.subplots(1, 2, figsize=(11, 4))
for path in runs:
    name = os.path.basename(path)[len("taylor_bar_"):-4]
    r = list(csv.DictReader(open(path), skipinitialspace=True))
    t = [float(x["time"]) * 1e6 for x in r]
    axs[0].plot(t, [(3.2e-3 + float(x["probe_foot_ux"])) * 1e3 for x in r], label=f"TL {name}")
    axs[1].plot(t, [(32.4e-3 + float(x["probe_top_uz"])) * 1e3 for x in r], label=f"TL {name}")
axs[0].axhspan(6.95, 7.14, color="grey", alpha=0.3, label="FE hexa / FV at 80 us (6.95-7.14)")
axs[1].axhspan(21.4, 21.7, color="grey", alpha=0.3, label="quoted final length (21.4-21.7)")
axs[0].set_ylabel("foot radius [mm]")
axs[1].set_ylabel("bar length [mm]")
for ax in axs:
    ax.set_xlabel("time [us]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
fig.suptitle("Taylor bar, 227 m/s, total Lagrangian, Hencky von Mises, linear hardening")
fig.tight_layout()
fig.savefig(os.path.join(out, "taylor_bar_geometry.png"), dpi=120)

fig, ax = plt.subplots(figsize=(6.5, 4.5))
path = runs[-1]
name = os.path.basename(path)[len("taylor_bar_"):-4]
r = list(csv.DictReader(open(path), skipinitialspace=True))
t = [float(x["time"]) * 1e6 for x in r]
for key, label in [("kinetic_energy", "kinetic"), ("internal_energy", "elastic (Hencky)"),
                   ("plastic_dissipation", "plastic dissipation"),
                   ("accumulated_numerical_dissipation", "numerical dissipation")]:
    ax.plot(t, [float(x[key]) for x in r], label=label)
ax.plot(t, [float(x["total_energy"]) + float(x["plastic_dissipation"])
            + float(x["accumulated_numerical_dissipation"]) for x in r], "k--",
        label="sum (= initial kinetic)")
ax.set_xlabel("time [us]")
ax.set_ylabel("energy of the quarter bar [J]")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
ax.set_title(f"Taylor bar {name}: energy transfer (Fig. 19a)")
fig.tight_layout()
fig.savefig(os.path.join(out, "taylor_bar_energy.png"), dpi=120)

# the time step: the spatial CFL bound follows the particles that clump at
# the wall in the total Lagrangian form (the paper's motivation for ALE)
fig, ax = plt.subplots(figsize=(6.5, 4.5))
for path in runs:
    name = os.path.basename(path)[len("taylor_bar_"):-4]
    r = list(csv.DictReader(open(path), skipinitialspace=True))[1:]
    ax.semilogy([float(x["time"]) * 1e6 for x in r], [float(x["dt"]) for x in r], label=f"TL {name}")
ax.set_xlabel("time [us]")
ax.set_ylabel("time step [s]")
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
ax.set_title("Taylor bar: time step (70), total Lagrangian")
fig.tight_layout()
fig.savefig(os.path.join(out, "taylor_bar_dt.png"), dpi=120)
