"""Charts of benchmarks/taylor_bar_ale.sh: the Taylor bar (§11.5) with the
paper's ALE (solved material motion) against total Lagrangian, as Fig. 19:
(a) energies, (b) accumulated numerical dissipation in % of E(0), (c) the
foot radius at X = (R, 0, 0), (d) the ALE / TL time-step ratio."""
import bisect
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1] if len(sys.argv) > 1 else "doc/results"


def load(path):
    r = list(csv.DictReader(open(path), skipinitialspace=True))
    return [{k: float(v) for k, v in x.items()} for x in r]


levels = sorted({os.path.basename(p)[len("taylor_bar_ale_"):-4]
                 for p in glob.glob(f"{out}/taylor_bar_ale_M*.csv")})
fig, ax = plt.subplots(2, 2, figsize=(11, 8))
for M in levels:
    runs = {m: load(f"{out}/taylor_bar_{m}_{M}.csv") for m in ("tl", "ale")
            if os.path.exists(f"{out}/taylor_bar_{m}_{M}.csv")}
    for m, R in runs.items():
        t = [x["time"] * 1e6 for x in R]
        E0 = R[0]["total_energy"] - R[0]["external_work"]
        ls = "-" if m == "ale" else "--"
        lab = f"{m.upper()} {M}"
        ax[0, 0].plot(t, [x["total_energy"] for x in R], ls, label=lab + " E")
        ax[0, 0].plot(t, [x["plastic_dissipation"] for x in R], ls,
                      label=lab + " plastic")
        ax[0, 1].plot(t, [100 * x["accumulated_numerical_dissipation"] / E0
                          for x in R], ls, label=lab)
        ax[1, 0].plot(t, [(3.2e-3 + x["probe_foot_ux"]) * 1e3 for x in R], ls,
                      label=lab)
    if "tl" in runs and "ale" in runs:
        T, A = runs["tl"], runs["ale"]
        tt = [x["time"] for x in T]
        ts, rs = [], []
        for y in A[1:-1]:
            j = min(max(bisect.bisect_left(tt, y["time"]), 1), len(T) - 2)
            ts.append(y["time"] * 1e6)
            rs.append(y["dt"] / T[j]["dt"])
        ax[1, 1].plot(ts, rs, label=M)
ax[0, 0].set(xlabel="t [us]", ylabel="energy [J]", title="(a) energies")
ax[0, 1].set(xlabel="t [us]", ylabel="% of E(0)",
             title="(b) accumulated numerical dissipation")
ax[1, 0].axhspan(6.95, 7.14, color="0.85", label="FE/FV reference")
ax[1, 0].set(xlabel="t [us]", ylabel="radius [mm]",
             title="(c) foot radius at X = (R, 0, 0)")
ax[1, 1].axhspan(2.0, 2.5, color="0.85", label="paper, Fig. 19d")
ax[1, 1].set(xlabel="t [us]", ylabel="dt ALE / dt TL", title="(d) time-step ratio",
             ylim=(0, 4))
for a in ax.flat:
    a.legend(fontsize=7)
    a.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(f"{out}/taylor_bar_ale.png", dpi=110)
print(f"wrote {out}/taylor_bar_ale.png")
