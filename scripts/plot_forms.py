"""Summary table and chart of benchmarks/forms.sh (doc/forms.md).

    /usr/bin/python3 scripts/plot_forms.py WORK_DIR OUT_DIR "HEADER"

WORK_DIR holds one directory per run (monitors.csv), NAME.log and the
file `outcomes` ("NAME EXIT_CODE" per line); writes
OUT_DIR/forms_taylor_bar.csv and OUT_DIR/forms_taylor_bar.png.
"""
import csv
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

work, out, header = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3]
runs = [l.split() for l in (work / "outcomes").read_text().splitlines()]


def load(name):
    rows = list(csv.DictReader(open(work / name / "monitors.csv"),
                               skipinitialspace=True))
    return [{k: float(v) for k, v in r.items() if v not in (None, "")}
            for r in rows]


lines = ["# " + header,
         "run,outcome,end_time_us,steps,foot_radius_mm,length_mm,"
         "min_neighbour_distance_ratio,energy_balance_over_E0,"
         "max_shifting_speed,min_J_psi,max_J_psi"]
data = {}
for name, rc in runs:
    R = load(name)
    data[name] = R
    x = R[-1]
    E0 = R[0]["total_energy"] - R[0]["external_work"]
    if rc == "0":
        outcome = "completed"
    else:
        m = re.search(r"cause: ([^)]+)\)", (work / (name + ".log")).read_text())
        outcome = "stopped (" + (m.group(1) if m else "exit " + rc) + ")"
    shift = ["", "", ""]
    if "max_shifting_speed" in x:
        shift = ["%.3g" % max(r["max_shifting_speed"] for r in R),
                 "%.4f" % min(r["min_J_psi"] for r in R),
                 "%.4f" % max(r["max_J_psi"] for r in R)]
    lines.append(",".join([
        name, outcome, "%.2f" % (x["time"] * 1e6), "%d" % x["step"],
        "%.3f" % ((3.2e-3 + x["probe_foot_ux"]) * 1e3),
        "%.3f" % ((32.4e-3 + x["probe_top_uz"]) * 1e3),
        "%.4f" % x["min_neighbour_distance_ratio"],
        "%.2e" % (x["energy_balance"] / E0)] + shift))
(out / "forms_taylor_bar.csv").write_text("\n".join(lines) + "\n")

fig, ax = plt.subplots(1, 2, figsize=(11, 4))
for name in [n for n, _ in runs if n.endswith("_227")]:
    R = data[name]
    R = [r for r in R if r["dt"] > 0]
    t = [r["time"] * 1e6 for r in R]
    ax[0].plot(t, [r["dt"] * 1e9 for r in R], label=name[:-4])
    ax[1].semilogy(t, [r["min_neighbour_distance_ratio"] for r in R],
                   label=name[:-4])
ax[0].set_xlabel("t [us]")
ax[0].set_ylabel("time step [ns]")
ax[1].set_xlabel("t [us]")
ax[1].set_ylabel("smallest current / referential neighbour distance")
ax[0].legend(fontsize=7)
ax[0].set_title("Taylor bar 227 m/s, M1")
ax[1].set_title(header, fontsize=7)
fig.tight_layout()
fig.savefig(out / "forms_taylor_bar.png", dpi=110)
