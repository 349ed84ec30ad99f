#!/usr/bin/python3
"""Charts of the ALE benchmarks (benchmarks/ale.sh) from doc/results/*.csv:

  ale_patch_errors.png        Fig. 3: L2 errors of v and theta in time,
                              complete ALE system and the reduced ones
  ale_twisting_twist.png      Fig. 11: tip twist angle, beta sweep against TL
  ale_twisting_dissipation.png Fig. 12: numerical dissipation in % of E(0)

    plot_ale.py doc/results
Prints the largest twist-angle difference to the total Lagrangian run.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f, skipinitialspace=True))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else "doc/results"
    # Fig. 3
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    labels = {"ale": "complete ALE system", "ale_without_J": "without J_Psi",
              "ale_without_F_J": "without F_Psi, J_Psi"}
    for f, lab in labels.items():
        p = os.path.join(d, f"ale_patch_{f}.csv")
        if not os.path.exists(p):
            continue
        r = read(p)
        floor = 1e-17
        axs[0].semilogy(r["time"], [max(e, floor) for e in r["l2_error_velocity"]], label=lab)
        axs[1].semilogy(r["time"], [max(e, floor) for e in r["l2_error_temperature"]], label=lab)
    axs[0].set_ylabel("relative L2 error of v")
    axs[1].set_ylabel("relative L2 error of theta")
    for a in axs:
        a.set_xlabel("time [s]")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("Translation with heat (M1, 625 particles, Mie-Gruneisen)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "ale_patch_errors.png"), dpi=120)

    # Fig. 11
    tl = read(os.path.join(d, "twisting_M3_np1.csv"))
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    for i, probe in enumerate(("A", "B")):
        axs[i].plot(tl["time"], tl[f"probe_{probe}_twist"], "k--", label="TL (M3)")
    worst = 0.0
    for b in ("0", "0.01", "0.015", "0.02"):
        p = os.path.join(d, f"ale_twisting_M3_beta{b}.csv")
        if not os.path.exists(p):
            continue
        r = read(p)
        for i, probe in enumerate(("A", "B")):
            axs[i].plot(r["time"], r[f"probe_{probe}_twist"], label=f"ALE beta = {b} m")
            # difference to TL at the common final time and over the run
            # interpolate TL onto the ALE times
            import bisect
            for t, a in zip(r["time"], r[f"probe_{probe}_twist"]):
                k = min(max(bisect.bisect_left(tl["time"], t), 1), len(tl["time"]) - 1)
                t0, t1 = tl["time"][k - 1], tl["time"][k]
                w = 0 if t1 == t0 else (t - t0) / (t1 - t0)
                ref = (1 - w) * tl[f"probe_{probe}_twist"][k - 1] + w * tl[f"probe_{probe}_twist"][k]
                worst = max(worst, abs(a - ref))
    for i, probe in enumerate(("A = [0.5, 6, 0.5]", "B = [-0.5, 6, -0.5]")):
        axs[i].set_xlabel("time [s]")
        axs[i].set_ylabel(f"accumulated twist at {probe} [rad]")
        axs[i].grid(alpha=0.3)
        axs[i].legend(fontsize=8)
    fig.suptitle("Twisting column, M3: ALE motion sweep against total Lagrangian")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "ale_twisting_twist.png"), dpi=120)
    print(f"largest twist-angle difference ALE vs TL (M3, all beta, both probes): {worst:.4f} rad")

    # Fig. 12
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))

    def pct(r):
        e0 = r["total_energy"][0]
        if "accumulated_numerical_dissipation" in r:
            acc = r["accumulated_numerical_dissipation"]
        else:  # older files: integrate the rate
            acc, total = [], 0.0
            for i, (rate, dt) in enumerate(zip(r["numerical_dissipation"], r["dt"])):
                total += rate * dt if i > 0 else 0.0
                acc.append(total)
        return [100 * a / e0 for a in acc]

    for b in ("0", "0.01", "0.015", "0.02"):
        p = os.path.join(d, f"ale_twisting_M3_beta{b}.csv")
        if os.path.exists(p):
            r = read(p)
            axs[0].plot(r["time"], pct(r), label=f"ALE M3, beta = {b} m")
    for M in ("M1", "M2", "M3"):
        p = os.path.join(d, f"ale_twisting_{M}_beta0.02.csv")
        if M == "M3":
            p = os.path.join(d, "ale_twisting_M3_beta0.02.csv")
        if os.path.exists(p):
            r = read(p)
            axs[1].plot(r["time"], pct(r), label=f"ALE {M}")
        ptl = os.path.join(d, f"twisting_{M}_np1.csv")
        if os.path.exists(ptl):
            r = read(ptl)
            axs[1].plot(r["time"], pct(r), "--", label=f"TL {M}")
    for a in axs:
        a.set_xlabel("time [s]")
        a.set_ylabel("numerical dissipation [% of E(0)]")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("Twisting column: numerical dissipation (64), accumulated")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "ale_twisting_dissipation.png"), dpi=120)
    for b in ("0", "0.01", "0.015", "0.02"):
        p = os.path.join(d, f"ale_twisting_M3_beta{b}.csv")
        if os.path.exists(p):
            print(f"M3 beta = {b}: dissipated {pct(read(p))[-1]:.2f}% of E(0)")
    for M in ("M1", "M2"):
        p = os.path.join(d, f"ale_twisting_{M}_beta0.02.csv")
        if os.path.exists(p):
            print(f"{M} beta = 0.02: dissipated {pct(read(p))[-1]:.2f}% of E(0)")


if __name__ == "__main__":
    main()
