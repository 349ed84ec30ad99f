#!/usr/bin/env python3
"""The robustness map of benchmarks/robustness.sh: one panel per scene and
swept parameter, methods x values, each cell completed (green), stopped by
the instability guard (red, with the time and the cause), refused (grey:
the method does not support the scene) or crashed (black).

    scripts/plot_robustness.py doc/results/robustness.csv [more.csv ...] out.png

(several CSV files: their rows together, e.g. the twisting and the Taylor
bar sweeps run separately)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = []
for name in sys.argv[1:-1]:
    rows += [r for r in csv.DictReader(
        (l for l in open(name) if not l.startswith("#")))]
panels = []
for r in rows:
    key = (r["scene"], r["parameter"])
    if key not in panels:
        panels.append(key)
methods = []
for r in rows:
    if r["method"] not in methods:
        methods.append(r["method"])
colour = {"completed": "#4caf50", "failed": "#e53935",
          "refused": "#bdbdbd", "crashed": "#212121"}
end = {"twisting": 0.1, "taylor": 8e-5}

fig, axes = plt.subplots(len(panels), 1,
                         figsize=(9, 1.1 + 1.25 * len(panels) * 1.0 + 0.3),
                         squeeze=False)
for ax, (scene, par) in zip(axes[:, 0], panels):
    sel = [r for r in rows if r["scene"] == scene and r["parameter"] == par]
    values = []
    for r in sel:
        if r["value"] not in values:
            values.append(r["value"])
    ms = [m for m in methods if any(r["method"] == m for r in sel)]
    for r in sel:
        i, j = values.index(r["value"]), ms.index(r["method"])
        ax.add_patch(plt.Rectangle((i, j), 0.95, 0.9,
                                   color=colour.get(r["outcome"], "k")))
        text = ""
        if r["outcome"] == "failed":
            t = float(r["time_s"])
            text = (f"{t * 1e6:.1f} us" if scene == "taylor" else
                    f"{t:.3f} s") + "\n" + r["cause"]
        elif r["outcome"] == "completed":
            text = "ok"
        elif r["outcome"] == "refused":
            text = "n/a"
        ax.text(i + 0.47, j + 0.45, text, ha="center", va="center",
                fontsize=6.5,
                color="white" if r["outcome"] != "refused" else "black")
    ax.set_xlim(0, len(values))
    ax.set_ylim(0, len(ms))
    ax.set_xticks([k + 0.47 for k in range(len(values))])
    ax.set_xticklabels(values, fontsize=8)
    ax.set_yticks([k + 0.45 for k in range(len(ms))])
    ax.set_yticklabels(ms, fontsize=8)
    ax.set_title(f"{scene}: {par} (to t = {end.get(scene, 0):g} s)",
                 fontsize=9)
    for s in ax.spines.values():
        s.set_visible(False)
    ax.tick_params(length=0)
fig.tight_layout()
fig.savefig(sys.argv[-1], dpi=130)
print("wrote", sys.argv[-1])
