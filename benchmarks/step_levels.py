#!/usr/bin/env python3
"""Summary and chart of benchmarks/step_levels.sh: per run, the cost of the
global step against ideal power-of-two levels of the particles' own stable
steps (issue 22, item 1).

Per row of monitors.csv (one global step dt), the global scheme updates N
particles; ideal levels of the particles' own steps dt_a, the finest level
at min_a dt_a, update sum_a 2^-l_a per step of that finest level. Over the
run:

  gain (same finest step)  = sum_rows N / sum_rows (N / g_row)
                           (g = multirate_ideal_gain, its harmonic mean)
  gain (own finest step)   = the same with each row's cost scaled by
                           dt / stable_step_min (the global step uses the
                           smallest referential distance of all pairs, a
                           particle's own step its own pairs')

    step_levels.py WORK_DIR OUT.csv OUT.png
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

work, out_csv, out_png = Path(sys.argv[1]), sys.argv[2], sys.argv[3]
rows = []
series = {}
for d in sorted(p for p in work.iterdir() if p.is_dir()):
    f = d / "monitors.csv"
    if not f.exists():
        continue
    r = list(csv.reader(open(f)))
    h = [x.strip() for x in r[0]]
    if "multirate_ideal_gain" not in h:
        continue
    col = {n: h.index(n) for n in
           ("time", "dt", "stable_step_min", "step_levels",
            "multirate_ideal_gain")}
    data = [[float(row[col[n]]) for n in col] for row in r[1:]]
    data = [x for x in data if x[1] > 0]  # rows after a step
    if not data:
        continue
    t, dt, dmin, levels, g = zip(*data)
    # the last step is shortened to hit the end time: leave it out
    if len(data) > 2:
        t, dt, dmin, levels, g = (x[:-1] for x in (t, dt, dmin, levels, g))
    n = len(g)
    gain_same = n / sum(1.0 / x for x in g)
    gain_own = sum(1.0 for _ in g) / sum(
        (1.0 / gi) * (di / mi) for gi, di, mi in zip(g, dt, dmin))
    log = d.with_suffix(".log").read_text() if d.with_suffix(
        ".log").exists() else ""
    end = "stopped" if "Error" in log else "reached"
    rows.append({
        "run": d.name, "steps": n, "end_time_us": 1e6 * t[-1],
        "end": end, "dt_first_over_last": dt[0] / dt[-1],
        "max_levels": int(max(levels)),
        "gain_same_finest_step": gain_same,
        "gain_own_finest_step": gain_own,
    })
    series[d.name] = (t, g)

with open(out_csv, "w", newline="") as fo:
    w = csv.DictWriter(fo, fieldnames=list(rows[0].keys()))
    w.writeheader()
    for r in rows:
        w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v)
                    for k, v in r.items()})
for r in rows:
    print(f"{r['run']:22s} {r['steps']:7d} steps to {r['end_time_us']:7.2f} us "
          f"({r['end']}), dt first/last {r['dt_first_over_last']:5.2f}, "
          f"levels {r['max_levels']}, ideal gain {r['gain_same_finest_step']:.2f}"
          f" (own finest step {r['gain_own_finest_step']:.2f})")

fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
for name, (t, g) in series.items():
    ax[0].plot([1e6 * x for x in t], g, label=name,
               ls="-" if "ale" in name else "--")
ax[0].set_xlabel("t [us]")
ax[0].set_ylabel("N / sum_a 2^-l_a  (ideal power-of-two levels)")
ax[0].set_title("Ideal multirate gain per step")
ax[0].legend(fontsize=7)
names = [r["run"] for r in rows]
ax[1].barh(names, [r["gain_same_finest_step"] for r in rows],
           label="same finest step")
ax[1].barh(names, [r["gain_own_finest_step"] for r in rows], alpha=0.4,
           label="own finest step")
ax[1].axvline(2.0, color="k", lw=0.8, ls=":")
ax[1].set_xlabel("particle-step cost: global / ideal levels, over the run")
ax[1].legend(fontsize=7)
ax[1].tick_params(axis="y", labelsize=7)
fig.tight_layout()
fig.savefig(out_png, dpi=120)
print("wrote", out_csv, out_png)
