#!/usr/bin/env python3
"""Necking convergence table and charts (issue 21 item 3).

    necking_convergence.py WORKDIR OUTDIR

WORKDIR holds one output directory per run, named METHOD_MK[_VARIANT]
(ale_M4, tl_M4, ale_M2_linear, ...), each with its NAME.log beside it, as
/tmp/h21n/queue.sh of doc/ale_plasticity.md's section "Necking
convergence" writes them. The values at the end (30 us) are read as
scripts/plot_forming.py reads them (monitors.csv: neck radius = R +
probe_neck_ux, hottest particle = max_temperature; the nodes within
0.05 L = 1.62 mm of the mid-plane from the last output). M1-M3 rows of the
standard setting that were not run here are taken from doc/ale_plasticity.md
(session 9, main c7c2077) and marked so.

The spacing in the neck, h_neck: (V_band / N_band)^(1/3) of the band z <
1.62 mm at 30 us (V_band from the outermost particle's radius in four
slices of the band), scaled by the same estimator's value on the initial
lattice so that h_neck = h at t = 0. h_axis: the axial distance between
the node on the axis at the mid-plane and the next one on the axis (the
axial spacing at the neck's centre; h at t = 0).

Writes OUTDIR/necking_convergence.csv and OUTDIR/necking_convergence.png.
"""
import csv
import glob
import math
import os
import re
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from read_vtu import read_vtu  # noqa: E402

R, L = 3.2e-3, 32.4e-3
BAND = 0.05 * L
LATTICE = {"M1": (5, 51), "M2": (7, 71), "M3": (9, 91), "M4": (11, 111), "M5": (13, 131)}
# session 9 (doc/ale_plasticity.md, "Necking"): neck [mm], hottest [K],
# band nodes, balance / E(0), steps
SESSION9 = {
    ("ale", "M1"): (1.492, 675.6, 39, 1.4e-4, 690),
    ("tl", "M1"): (1.611, 653.6, 30, -2.0e-4, 573),
    ("ale", "M2"): (1.283, 740.1, 104, -1.9e-5, 1242),
    ("tl", "M2"): (1.462, 669.4, 52, -1.0e-4, 878),
    ("ale", "M3"): (1.122, 884.0, 162, 1.6e-4, 2026),
    ("tl", "M3"): (1.358, 682.3, 81, -6.2e-5, 1220),
}
work, out = sys.argv[1], sys.argv[2]


def monitors(d):
    rows = list(csv.reader(open(os.path.join(d, "monitors.csv")), skipinitialspace=True))
    data = {h: [] for h in rows[0]}
    for r in rows[1:]:
        for h, x in zip(rows[0], r):
            data[h].append(float(x))
    return data


def vtu(d, which):
    pv = sorted(glob.glob(os.path.join(d, "solution_*.pvtu")))
    if not pv:
        return None
    stem = pv[which][: -len(".pvtu")]
    pieces = [read_vtu(p) for p in sorted(glob.glob(stem + ".*.vtu"))]
    x = np.concatenate([p["Points"] for p in pieces])
    return x[np.argsort(np.concatenate([p["particle_id"] for p in pieces]))]


def last_fields(d):
    stem = sorted(glob.glob(os.path.join(d, "solution_*.pvtu")))[-1][: -len(".pvtu")]
    pieces = [read_vtu(p) for p in sorted(glob.glob(stem + ".*.vtu"))]
    out = {k: np.concatenate([p[k] for p in pieces]) for k in ("temperature", "J_Psi") if k in pieces[0]}
    out["TIME"] = pieces[0]["TIME"]
    return out


def band_spacing(x):
    """(V_band / N_band)^(1/3) and the mean axial gap on the axis."""
    z, r = x[:, 2], np.hypot(x[:, 0], x[:, 1])
    inb = z < BAND
    edges = np.linspace(0, BAND, 5)
    V = 0.0
    for a, b in zip(edges[:-1], edges[1:]):
        s = inb & (z >= a) & (z < b)
        rmax = r[s].max() if s.any() else r[inb].max()
        V += math.pi / 4 * rmax**2 * (b - a)
    return (V / inb.sum()) ** (1 / 3), int(inb.sum())


def axis_gap(x0, x1):
    """The axial distance at the end between the two nodes nearest the
    mid-plane of those on the axis at t = 0 (rows in particle_id order)."""
    axis = np.sort(x1[np.hypot(x0[:, 0], x0[:, 1]) < 1e-9, 2])
    return axis[1] - axis[0]


def at(m, key, t):
    """The monitor @p key at the last row with time <= t."""
    i = max(k for k, x in enumerate(m["time"]) if x <= t + 1e-12)
    return m[key][i]


rows = []
seen = set()
for d in sorted(glob.glob(os.path.join(work, "*"))):
    name = os.path.basename(d)
    m_ = re.fullmatch(r"(ale|tl)_(M\d)(?:_(\w+))?", name)
    if not os.path.isdir(d) or not m_ or not os.path.exists(d + ".done"):
        continue
    meth, res, variant = m_.group(1), m_.group(2), m_.group(3) or "standard"
    m = monitors(d)
    log = open(d + ".log").read()
    stop = re.search(r"Error: (.*)", log)
    parts = re.search(r"(\d+) particles on", log)
    E0 = m["total_energy"][0] - (0 if m["external_work"][0] != m["external_work"][0] else m["external_work"][0])
    W = m["external_work"][-1]
    W = 0.0 if W != W else W
    bal = m["total_energy"][-1] + m["accumulated_numerical_dissipation"][-1] - W - E0
    h = R / LATTICE[res][0]
    row = {
        "run": name,
        "method": meth.upper(),
        "resolution": res,
        "variant": variant,
        "source": "this session",
        "particles": parts.group(1) if parts else "",
        "h_mm": "%.4f" % (1e3 * h),
        "end_time_us": "%.2f" % (1e6 * m["time"][-1]),
        "stopped": stop.group(1)[:120].replace(",", ";") if stop else "",
        "neck_radius_mm": "%.4f" % (1e3 * (R + m["probe_neck_ux"][-1])),
        "half_elongation_mm": "%.4f" % (1e3 * m["probe_top_uz"][-1]),
        "max_temperature_K": "%.1f" % m["max_temperature"][-1],
        "neck_radius_20us_mm": "%.4f" % (1e3 * (R + at(m, "probe_neck_ux", 20e-6))),
        "max_temperature_20us_K": "%.1f" % at(m, "max_temperature", 20e-6),
        "plastic_dissipation_J": "%.4g" % m["plastic_dissipation"][-1],
        "E0_J": "%.4g" % E0,
        "balance_over_E0": "%.2g" % (bal / E0),
        "steps": int(m["step"][-1]),
        "min_neighbour_distance_ratio": "%.3f" % m["min_neighbour_distance_ratio"][-1],
    }
    x0, x1 = vtu(d, 0), vtu(d, -1)
    if x0 is not None and x1 is not None and len(glob.glob(os.path.join(d, "solution_*.pvtu"))) > 1:
        e0, n0 = band_spacing(x0)
        e1, n1 = band_spacing(x1)
        g1 = axis_gap(x0, x1)
        row["band_nodes"] = n1
        row["h_neck_mm"] = "%.4f" % (1e3 * h * e1 / e0)
        row["h_axis_mm"] = "%.4f" % (1e3 * g1)
        last = last_fields(d)
        if "J_Psi" in last:
            row["J_Psi_min"] = "%.3f" % last["J_Psi"].min()
            row["J_Psi_at_hottest"] = "%.3f" % last["J_Psi"][np.argmax(last["temperature"])]
        row["last_output_us"] = "%.2f" % (1e6 * last["TIME"][0])
    rows.append(row)
    seen.add((meth, res, variant))
for (meth, res), v in SESSION9.items():
    if (meth, res, "standard") in seen:
        continue
    rows.append({
        "run": "%s_%s" % (meth, res), "method": meth.upper(), "resolution": res,
        "variant": "standard", "source": "doc session 9 (main c7c2077)",
        "h_mm": "%.4f" % (1e3 * R / LATTICE[res][0]), "end_time_us": "30.00",
        "neck_radius_mm": "%.4f" % v[0], "max_temperature_K": "%.1f" % v[1],
        "band_nodes": v[2], "balance_over_E0": "%.2g" % v[3], "steps": v[4]})
rows.sort(key=lambda r: (r["variant"] != "standard", r["variant"], r["method"], r["resolution"]))
keys = []
for r in rows:
    keys += [k for k in r if k not in keys]
with open(os.path.join(out, "necking_convergence.csv"), "w") as f:
    f.write(",".join(keys) + "\n")
    for r in rows:
        f.write(",".join(str(r.get(k, "")) for k in keys) + "\n")
print(open(os.path.join(out, "necking_convergence.csv")).read())

# the successive changes of the standard runs and their ratios
for meth in ("ALE", "TL"):
    s = [r for r in rows if r["method"] == meth and r["variant"] == "standard"
         and r["end_time_us"] == "30.00"]
    s.sort(key=lambda r: r["resolution"])
    for q in ("neck_radius_mm", "max_temperature_K", "neck_radius_20us_mm", "max_temperature_20us_K"):
        s = [r for r in rows if r["method"] == meth and r["variant"] == "standard"
             and (r["end_time_us"] == "30.00" or "20us" in q) and r.get(q)]
        s.sort(key=lambda r: r["resolution"])
        v = [float(r[q]) for r in s]
        d = [b - a for a, b in zip(v[:-1], v[1:])]
        rat = ["%.2f" % (d[i] / d[i - 1]) if d[i - 1] else "-" for i in range(1, len(d))]
        print(meth, q, [r["resolution"] for r in s], v,
              "changes", ["%.4g" % x for x in d], "ratios", rat)

# the chart: neck radius and hottest particle against h (and h_neck) at
# 30 us (the runs that reach it) and at 20 us (every run reaches it)
fig, ax = plt.subplots(2, 2, figsize=(11, 8))
style = {"ALE": ("o-", "tab:red"), "TL": ("s--", "tab:blue")}
panels = [(ax[0, 0], "neck_radius_mm", "neck radius at 30 us [mm]", True),
          (ax[0, 1], "max_temperature_K", "hottest particle at 30 us [K]", True),
          (ax[1, 0], "neck_radius_20us_mm", "neck radius at 20 us [mm]", False),
          (ax[1, 1], "max_temperature_20us_K", "hottest particle at 20 us [K]", False)]
for a, q, ylabel, at30 in panels:
    for meth in ("ALE", "TL"):
        s = sorted((r for r in rows if r["method"] == meth and r["variant"] == "standard"
                    and (r["end_time_us"] == "30.00" or not at30) and r.get(q)),
                   key=lambda r: r["resolution"])
        mk, c = style[meth]
        h = [float(r["h_mm"]) for r in s]
        y = [float(r[q]) for r in s]
        a.plot(h, y, mk, color=c, label="%s against h (lattice)" % meth)
        for hh, yy, r in zip(h, y, s):
            a.annotate(r["resolution"], (hh, yy), fontsize=7, xytext=(3, 3), textcoords="offset points")
        hn = [(float(r["h_neck_mm"]), float(r[q])) for r in s if r.get("h_neck_mm")]
        if at30 and hn:
            a.plot(*zip(*hn), mk[0] + ":", color=c, mfc="none", label="%s against h_neck (band)" % meth)
        for var in sorted({r["variant"] for r in rows} - {"standard", "linear"}):
            v = sorted(((float(r["h_mm"]), float(r[q])) for r in rows
                        if r["method"] == meth and r["variant"] == var and r.get(q)
                        and (r["end_time_us"] == "30.00" or not at30)))
            if v:
                a.plot(*zip(*v), "x-", color=c, lw=0.6, alpha=0.7)
                a.annotate("%s %s" % (meth, var), v[0], fontsize=6, xytext=(3, -8),
                           textcoords="offset points")
    a.set_ylabel(ylabel)
    a.set_xlabel("particle spacing [mm]")
    a.invert_xaxis()
    a.grid(alpha=0.3)
    a.legend(fontsize=7)
fig.suptitle("Stretching bar (§11.6): refinement, ALE and TL (x: the variants, at the lattice h)", fontsize=10)
fig.tight_layout()
fig.savefig(os.path.join(out, "necking_convergence.png"), dpi=110)

# Fig. 23b's axes: "radius reduction as function of elongation of the bar";
# left the neck radius against the half bar's elongation, right the radius
# reduction R - r against the full bar's elongation (2 x the half's)
fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
vcolour = {"linear": "black", "alphavol": "tab:brown", "nosoft": "tab:olive", "delta005": "tab:pink"}
colour = {"M1": "tab:blue", "M2": "tab:orange", "M3": "tab:green", "M4": "tab:red", "M5": "tab:purple"}
for d in sorted(glob.glob(os.path.join(work, "*"))):
    m_ = re.fullmatch(r"(ale|tl)_(M\d)(?:_(\w+))?", os.path.basename(d))
    if not m_ or not os.path.exists(d + ".done"):
        continue
    meth, res, variant = m_.group(1), m_.group(2), m_.group(3)
    m = monitors(d)
    u = [1e3 * x for x in m["probe_top_uz"]]
    r = [1e3 * (R + x) for x in m["probe_neck_ux"]]
    ls = {"ale": "-", "tl": "--"}[meth]
    c = colour[res] if not variant else vcolour.get(variant, "grey")
    lab = "%s %s%s" % (meth.upper(), res, " " + variant if variant else "")
    lw = 1.2 if not variant else 0.8
    ax[0].plot(u, r, ls, color=c, label=lab, lw=lw)
    ax[1].plot([2 * x for x in u], [1e3 * R - y for y in r], ls, color=c, label=lab, lw=lw)
ax[0].set_xlabel("elongation of the half bar [mm]")
ax[0].set_ylabel("neck radius r [mm]")
ax[1].set_xlabel("elongation of the full bar [mm]")
ax[1].set_ylabel("radius reduction R - r [mm]")
for a in ax:
    a.grid(alpha=0.3)
    a.legend(fontsize=6, ncol=2)
fig.suptitle("Stretching bar: the neck against the elongation, both readings of Fig. 23b's axes", fontsize=10)
fig.tight_layout()
fig.savefig(os.path.join(out, "necking_fig23b.png"), dpi=110)
