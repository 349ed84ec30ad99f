"""Chart and summary of benchmarks/taylor_bar_ale_balance.sh: the energy
balance E + D_num + D_plastic + D_return - W_ext - E(0) over E(0) of the
Taylor bar ALE (prm/taylor_bar_ale.prm) against time, M1-M3, for the
paper's remap, the prm file's (the consistent remap), the prm file with
two more options of ours and the prm file with multirate steps (ours).

    plot_taylor_bar_ale_balance.py WORK_DIR OUT_DIR
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

work, out = sys.argv[1:3]
variants = [("paper", "paper's remap (Plastic remap energy = free)"),
            ("prm", "prm file (consistent remap, ours)"),
            ("options", "prm file + volumetric correction + boundary-"
                        "consistent pairs (ours)"),
            ("multirate", "prm file, multirate steps (ours)")]
levels = ["M1", "M2", "M3"]
styles = {"M1": ":", "M2": "--", "M3": "-"}
colours = {"paper": "tab:red", "prm": "tab:blue", "options": "tab:green",
           "multirate": "tab:purple"}
rows = []
fig, ax = plt.subplots(figsize=(7.5, 4.5))
for v, label in variants:
    for M in levels:
        path = os.path.join(work, f"{v}_{M}", "monitors.csv")
        if not os.path.exists(path):
            continue
        R = [{k: float(x) for k, x in r.items()}
             for r in csv.DictReader(open(path), skipinitialspace=True)]
        E0 = R[0]["total_energy"] - R[0]["external_work"]
        t = [r["time"] * 1e6 for r in R]
        b = [100 * r["energy_balance"] / E0 for r in R]
        ax.plot(t, b, styles[M], color=colours[v])
        x = R[-1]
        rows.append([v, M, int(x["step"]), f"{x['time']:.6g}",
                     f"{x['energy_balance'] / E0:.4e}",
                     f"{max(abs(y) for y in b) / 100:.4e}",
                     f"{x['plastic_dissipation']:.4f}",
                     f"{x.get('remap_return_loss', float('nan')) / E0:.4e}",
                     f"{(3.2e-3 + x['probe_foot_ux']) * 1e3:.3f}",
                     f"{(32.4e-3 + x['probe_top_uz']) * 1e3:.3f}",
                     f"{x['min_neighbour_distance_ratio']:.4f}",
                     f"{min(r['min_neighbour_distance_ratio'] for r in R):.4f}"])
ax.axhspan(-0.3, 0.3, color="0.9")
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
handles = [Line2D([], [], color=colours[v], label=label) for v, label in variants]
handles += [Line2D([], [], color="k", ls=styles[M], label=M) for M in levels]
handles.append(Patch(color="0.9", label="issue 21's target, |balance| <= 0.3%"))
ax.axhline(0, color="k", lw=0.5)
ax.set_xlabel("t [us]")
ax.set_ylabel("energy balance / E(0) [%]")
ax.set_title("Taylor bar ALE (solved motion): energy balance")
ax.legend(handles=handles, fontsize=7, loc="upper left")
fig.tight_layout()
fig.savefig(os.path.join(out, "taylor_bar_ale_balance.png"), dpi=110)
with open(os.path.join(out, "taylor_bar_ale_balance.csv"), "w") as f:
    w = csv.writer(f)
    w.writerow(["settings", "resolution", "steps", "time_s", "balance_over_E0",
                "max_abs_balance_over_E0", "plastic_dissipation_J",
                "return_loss_over_E0",
                "foot_radius_mm", "length_mm", "regularity_end",
                "regularity_min"])
    w.writerows(rows)
print(f"wrote {out}/taylor_bar_ale_balance.png and .csv ({len(rows)} runs)")
