#!/usr/bin/env python3
"""Summary and charts of benchmarks/forming.sh.

    plot_forming.py WORKDIR OUTDIR RANKS

WORKDIR holds one output directory per run (stretching_{ale,tl}_M*,
coining_{ale,tl}_M*) with its .log and .wall; writes OUTDIR/forming.csv,
OUTDIR/forming_<run>.csv (monitors, thinned) and OUTDIR/forming_*.png.
"""
import csv
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from read_vtu import read_vtu  # noqa: E402

R, L = 3.2e-3, 32.4e-3
work, out, ranks = sys.argv[1], sys.argv[2], sys.argv[3]


def monitors(d):
    rows = list(csv.reader(open(os.path.join(d, "monitors.csv")), skipinitialspace=True))
    head = rows[0]
    data = {h: [] for h in head}
    for r in rows[1:]:
        for h, x in zip(head, r):
            data[h].append(float(x))
    return head, rows, data


def last_vtu(d):
    """Points and fields of the last output (all ranks' pieces)."""
    pv = sorted(glob.glob(os.path.join(d, "solution_*.pvtu")))
    if not pv:
        return None
    stem = pv[-1][: -len(".pvtu")]
    merged = {}
    for piece in sorted(glob.glob(stem + ".*.vtu")):
        v = read_vtu(piece)
        for k, a in v.items():
            if k in ("CYCLE", "TIME", "connectivity", "offsets", "types"):
                merged[k] = a
                continue
            merged[k] = a if k not in merged else __import__("numpy").concatenate([merged[k], a])
    return merged


summary = []
runs = sorted(d for d in glob.glob(os.path.join(work, "*")) if os.path.isdir(d))
for d in runs:
    name = os.path.basename(d)
    if not os.path.exists(os.path.join(d, "monitors.csv")):
        continue
    head, rows, m = monitors(d)
    k = max(1, (len(rows) - 1) // 400)
    body = rows[1:]
    keep = body[::k] + ([body[-1]] if (len(body) - 1) % k else [])
    with open(os.path.join(out, "forming_%s.csv" % name), "w") as f:
        f.write(", ".join(head) + "\n")
        for r in keep:
            f.write(", ".join(r) + "\n")
    log = open(d + ".log").read()
    wall = float(open(d + ".wall").read())
    particles = re.search(r"(\d+) particles on", log)
    stop = re.search(r"Error: (.*)", log)
    # W_ext is not tracked with ALE (NaN): the balance is then that of a
    # closed body, or not available where work enters
    W = [0.0 if x != x else x for x in m["external_work"]]
    tracked = not any(x != x for x in m["external_work"])
    m["external_work"] = W
    E0 = m["total_energy"][0] - m["external_work"][0]
    thermal = "max_temperature" in m
    bal = (
        m["total_energy"][-1]
        + m["accumulated_numerical_dissipation"][-1]
        - m["external_work"][-1]
        + (0 if thermal else m["plastic_dissipation"][-1])
        - E0
    )
    scale = max(E0, max(abs(w) for w in m["external_work"]))
    B = m["ballistic_energy"]
    growth = max([B[i + 1] - B[i] for i in range(len(B) - 1)] + [0.0])
    row = {
        "run": name,
        "ranks": ranks,
        "particles": particles.group(1) if particles else "",
        "end_time_s": "%.4g" % m["time"][-1],
        "steps": int(m["step"][-1]),
        "wall_s": "%.1f" % wall,
        "stopped_by_guard": (
            stop.group(1).split(" The last good state")[0][:160].replace(",", ";")
            if stop
            else ""
        ),
        "energy_balance_error": ("%.3g" % (bal / scale))
        if (tracked or not name.startswith("coining"))
        else "n/a (W_ext not tracked with ALE)",
        "ballistic_max_increase_over_E0": ("%.2g" % (growth / scale))
        if not name.startswith("coining")
        else "n/a (driven)",
        "plastic_dissipation_J": "%.4g" % m["plastic_dissipation"][-1],
        "numerical_dissipation_J": "%.4g" % m["accumulated_numerical_dissipation"][-1],
    }
    if name.startswith("stretching"):
        row["neck_radius_mm"] = "%.4f" % (1e3 * (R + m["probe_neck_ux"][-1]))
        row["half_elongation_mm"] = "%.4f" % (1e3 * m["probe_top_uz"][-1])
        row["max_temperature_K"] = "%.1f" % m["max_temperature"][-1]
        v = last_vtu(d)
        if v is not None:
            z = v["Points"][:, 2]
            row["nodes_within_1.62mm_of_midplane"] = int((z < 0.05 * L).sum())
    else:
        row["probe_ux_mm"] = "%.4f" % (1e3 * m["probe_coin_ux"][-1])
        row["probe_uy_mm"] = "%.4f" % (1e3 * m["probe_coin_uy"][-1])
    row["min_neighbour_distance_ratio"] = "%.3f" % m["min_neighbour_distance_ratio"][-1]
    summary.append((row, m))

keys = []
for row, _ in summary:
    for k in row:
        if k not in keys:
            keys.append(k)
with open(os.path.join(out, "forming.csv"), "w") as f:
    f.write(",".join(keys) + "\n")
    for row, _ in summary:
        f.write(",".join(str(row.get(k, "")) for k in keys) + "\n")

style = {"ale": "-", "tl": "--"}
# one colour per resolution, the line style per method
colour = {"M1": "tab:blue", "M2": "tab:orange", "M3": "tab:green"}
stretch = [(r, m) for r, m in summary if r["run"].startswith("stretching")]
if stretch:
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    for r, m in stretch:
        meth, res = r["run"].split("_")[1:3]
        lab = "%s %s" % (meth.upper(), res)
        t = [1e6 * x for x in m["time"]]
        ls, c = style[meth], colour.get(res)
        ax[0].plot(t, m["kinetic_energy"], ls, color=c, alpha=0.5, label="K, " + lab)
        ax[0].plot(t, m["ballistic_energy"], ls, color=c, label="Ballistic, " + lab)
        ax[1].plot([1e3 * u for u in m["probe_top_uz"]],
                   [1e3 * (R + u) for u in m["probe_neck_ux"]], ls, color=c, label=lab)
        ax[2].plot(t, m["max_temperature"], ls, color=c, label=lab)
    ax[0].set_xlabel("t [us]")
    ax[0].set_ylabel("energy [J] (quarter bar)")
    ax[0].set_title("energies (Fig. 23a)")
    ax[1].set_xlabel("elongation of the half bar [mm]")
    ax[1].set_ylabel("neck radius [mm]")
    ax[1].set_title("neck radius (Fig. 23b)")
    ax[2].set_xlabel("t [us]")
    ax[2].set_ylabel("hottest particle [K]")
    ax[2].set_title("temperature")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "forming_stretching_bar.png"), dpi=110)

coin = [(r, m) for r, m in summary if r["run"].startswith("coining")]
if coin:
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for r, m in coin:
        meth, res = r["run"].split("_")[1:3]
        lab = "%s %s" % (meth.upper(), res)
        t = [1e6 * x for x in m["time"]]
        c = colour.get(res)
        ax[0].plot(t, [1e3 * u for u in m["probe_coin_ux"]], style[meth], color=c, label=lab)
        ax[1].plot(t, [1e3 * u for u in m["probe_coin_uy"]], style[meth], color=c, label=lab)
    for a, c in zip(ax, ["horizontal", "vertical"]):
        a.set_xlabel("t [us]")
        a.set_ylabel("%s displacement [mm]" % c)
        a.set_title("X = [0.0125, 0.01, 0.0003125] (Fig. 26)")
        a.grid(alpha=0.3)
        a.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "forming_coining.png"), dpi=110)
print(open(os.path.join(out, "forming.csv")).read())
