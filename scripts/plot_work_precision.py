#!/usr/bin/env python3
"""Work-precision charts of benchmarks/work_precision.sh: per study, the
error against the whole process's wall time and against the number of
nodes, one line per method and rank count (solid: 1 rank, dashed: 2).

    scripts/plot_work_precision.py doc/results/work_precision.csv out.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = [r for r in csv.DictReader(
    (l for l in open(sys.argv[1]) if not l.startswith("#")))]
studies = [s for s in ("manufactured", "twisting")
           if any(r["study"] == s for r in rows)]
error_of = {"manufactured": ("error_velocity", "relative L2 error of v at t = 1 ms"),
            "twisting": ("error_twist_A",
                         "L2 error of the twist history at A\n(against FV M5)")}
colours = {"tl_sph": "C0", "ale_sph": "C1", "ctlf": "C2", "tl_fv": "C3",
           "ale_fv": "C4", "vs_sph": "C5", "ur_sph": "C6",
           "ur_update_sph": "C7", "eul_sph": "C8"}
fig, axes = plt.subplots(len(studies), 2, figsize=(10, 4 * len(studies)),
                         squeeze=False)
for i, study in enumerate(studies):
    key, label = error_of[study]
    sel = [r for r in rows if r["study"] == study and r[key]]
    for method in colours:
        for np_ in ("1", "2"):
            pts = [r for r in sel if r["method"] == method and r["ranks"] == np_]
            if not pts:
                continue
            pts.sort(key=lambda r: int(r["nodes"]))
            err = [float(r[key]) for r in pts]
            style = dict(color=colours[method], marker="o",
                         ls="-" if np_ == "1" else "--",
                         label=f"{method}, {np_} rank{'s' if np_ != '1' else ''}")
            axes[i, 0].loglog([float(r["wall_s"]) for r in pts], err, **style)
            axes[i, 1].loglog([int(r["nodes"]) for r in pts], err, **style)
    axes[i, 0].set_xlabel("wall time, whole process [s]")
    axes[i, 1].set_xlabel("nodes (particles / mesh vertices)")
    for ax in axes[i]:
        ax.set_ylabel(label)
        ax.set_title(study)
        ax.grid(True, which="both", alpha=0.3)
    axes[i, 1].legend(fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=130)
print("wrote", sys.argv[2])
