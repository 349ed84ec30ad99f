#!/usr/bin/python3
"""Convergence (Fig. 5) and work-precision charts of the manufactured solution.

    plot_manufactured.py doc/results/manufactured.csv PREFIX
Writes PREFIX_convergence.png (relative L2 errors against dx, slope-2 guide)
and PREFIX_work.png (error against wall time); prints the observed orders.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
for r in rows:  # one series per (formulation, boundary treatment)
    r["formulation"] = r["formulation"] + (", " + r["boundary"] if "boundary" in r else "")
prefix = sys.argv[2]
fields = [("error_velocity", "v"), ("error_stress", "P"), ("error_temperature", "theta")]
interior = "interior_error_velocity" in rows[0]
forms = sorted({r["formulation"] for r in rows})
fig, axs = plt.subplots(1, 3, figsize=(13, 5))
for i, (key, name) in enumerate(fields):
    for f in forms:
        rr = sorted((r for r in rows if r["formulation"] == f), key=lambda r: -float(r["dx"]))
        dx = [float(r["dx"]) for r in rr]
        e = [float(r[key]) for r in rr]
        axs[i].loglog(dx, e, "o-", label=f)
        orders = [math.log(e[k - 1] / e[k]) / math.log(dx[k - 1] / dx[k]) for k in range(1, len(e))]
        print(f"{f:34s} {name:6s} errors " + " ".join(f"{x:.3e}" for x in e)
              + "  orders " + " ".join(f"{o:.2f}" for o in orders))
        if interior:
            ei = [float(r["interior_" + key]) for r in rr]
            if "dummy" not in f:
                axs[i].loglog(dx, ei, "^:", label=f + ", interior [0.25, 0.75]^3")
            oi = [math.log(ei[k - 1] / ei[k]) / math.log(dx[k - 1] / dx[k]) for k in range(1, len(ei))]
            print(f"{f:34s} {name:6s} interior errors " + " ".join(f"{x:.3e}" for x in ei)
                  + "  orders " + " ".join(f"{o:.2f}" for o in oi))
    x0 = [float(r["dx"]) for r in rows if r["formulation"] == forms[0]]
    e0 = [float(r[key]) for r in rows if r["formulation"] == forms[0]]
    axs[i].loglog(x0, [e0[0] * (x / x0[0]) ** 2 for x in x0], "k--", label="slope 2")
    axs[i].set_xlabel("particle spacing dx [m]")
    axs[i].set_ylabel(f"relative L2 error of {name}")
    axs[i].grid(alpha=0.3, which="both")
    axs[i].xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
handles, labels = axs[0].get_legend_handles_labels()
fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=9)
fig.suptitle("Manufactured solution, t = 1e-3 s (Mie-Gruneisen): Dirichlet data on dummy particles or on the face particles")
fig.tight_layout(rect=(0, 0.12, 1, 0.95))
fig.savefig(prefix + "_convergence.png", dpi=120)

fig, ax = plt.subplots(figsize=(6, 4.5))
for f in forms:
    rr = [r for r in rows if r["formulation"] == f]
    ax.loglog([float(r["wall_s"]) for r in rr], [float(r["error_velocity"]) for r in rr], "o-", label=f"{f}: v")
    ax.loglog([float(r["wall_s"]) for r in rr], [float(r["error_stress"]) for r in rr], "s--", label=f"{f}: P")
ax.set_xlabel("wall time, 1 rank [s]")
ax.set_ylabel("relative L2 error")
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
ax.set_title("Work-precision, manufactured solution")
fig.tight_layout()
fig.savefig(prefix + "_work.png", dpi=120)
