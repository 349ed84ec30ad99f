#!/usr/bin/python3
"""Turn one or more alesph monitors.csv files into PNG charts.

    plot_monitors.py RUN/monitors.csv [RUN2/monitors.csv ...]
                     [--labels M1,M2,M3] [--output PREFIX]

Writes PREFIX_energy.png (kinetic, internal, total energy and the energy the
upwinding dissipated), PREFIX_dissipation.png (rate (64)), PREFIX_momentum.png
(linear and angular momentum), PREFIX_probes.png (probe displacement and
accumulated twist) and PREFIX_twist.png (accumulated twist alone). With several files each curve is labelled, which makes
refinement and method comparisons one command.
Uses only Debian's python3-matplotlib.
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f, skipinitialspace=True))
    data = {k: [float(r[k]) for r in rows] for k in rows[0]}
    # accumulated numerical dissipation: integral of the rate over dt
    acc, total = [], 0.0
    for i, (rate, dt) in enumerate(zip(data["numerical_dissipation"], data["dt"])):
        if i > 0:
            total += rate * dt
        acc.append(total)
    data["accumulated"] = acc
    return data


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+")
    ap.add_argument("--labels", default=None)
    ap.add_argument("--output", default="monitors")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    labels = args.labels.split(",") if args.labels else args.files
    runs = [(lab, read(f)) for lab, f in zip(labels, args.files)]
    multi = len(runs) > 1

    def lab(run_label, what):
        return f"{run_label}: {what}" if multi else what

    # energies
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, d in runs:
        t = d["time"]
        ax.plot(t, d["kinetic_energy"], label=lab(name, "kinetic"))
        ax.plot(t, d["internal_energy"], label=lab(name, "internal"))
        ax.plot(t, d["total_energy"], label=lab(name, "total"))
        ax.plot(t, d["accumulated"], "--", label=lab(name, "dissipated (64)"))
    ax.set_xlabel("time [s]")
    ax.set_ylabel("energy [J]")
    ax.set_title(args.title + " energies")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.output + "_energy.png", dpi=120)

    # dissipation rate, in % of the initial energy when accumulated
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    for name, d in runs:
        e0 = d["total_energy"][0] or 1.0
        axs[0].plot(d["time"][1:], d["numerical_dissipation"][1:], label=name)
        axs[1].plot(d["time"], [100 * a / e0 for a in d["accumulated"]], label=name)
    axs[0].set_ylabel("numerical dissipation rate (64) [W]")
    axs[1].set_ylabel("accumulated numerical dissipation [% of E(0)]")
    for a in axs:
        a.set_xlabel("time [s]")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle(args.title)
    fig.tight_layout()
    fig.savefig(args.output + "_dissipation.png", dpi=120)

    # momenta
    fig, axs = plt.subplots(1, 2, figsize=(10, 4))
    for name, d in runs:
        a0 = [d["angular_momentum_" + c][0] for c in "xyz"]
        norm0 = sum(x * x for x in a0) ** 0.5
        for i, c in enumerate("xyz"):
            axs[0].plot(d["time"], d["linear_momentum_" + c], label=lab(name, c))
            if norm0 > 0:
                drift = [(x - a0[i]) / norm0 for x in d["angular_momentum_" + c]]
            else:
                drift = d["angular_momentum_" + c]
            axs[1].plot(d["time"], drift, label=lab(name, c))
    axs[0].set_ylabel("linear momentum [kg m/s]")
    axs[1].set_ylabel("angular momentum change (A(t) - A(0)) / |A(0)|")
    axs[1].set_yscale("symlog", linthresh=1e-15)
    for a in axs:
        a.set_xlabel("time [s]")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle(args.title)
    fig.tight_layout()
    fig.savefig(args.output + "_momentum.png", dpi=120)

    # probes
    probes = sorted({k.split("_")[1] for k in runs[0][1] if k.startswith("probe_")})
    if probes:
        fig, axs = plt.subplots(len(probes), 2, figsize=(10, 3.6 * len(probes)),
                                squeeze=False)
        for i, p in enumerate(probes):
            for name, d in runs:
                for c in ("ux", "uy", "uz"):
                    axs[i][0].plot(d["time"], d[f"probe_{p}_{c}"], label=lab(name, c))
                axs[i][1].plot(d["time"], d[f"probe_{p}_twist"], label=name)
            axs[i][0].set_ylabel(f"probe {p} displacement [m]")
            axs[i][1].set_ylabel(f"probe {p} accumulated twist [rad]")
            for a in axs[i]:
                a.set_xlabel("time [s]")
                a.grid(alpha=0.3)
                a.legend(fontsize=7)
        fig.suptitle(args.title)
        fig.tight_layout()
        fig.savefig(args.output + "_probes.png", dpi=120)

        # accumulated twist alone, one panel per probe
        fig, axs = plt.subplots(1, len(probes), figsize=(5 * len(probes), 4),
                                squeeze=False)
        for i, p in enumerate(probes):
            for name, d in runs:
                axs[0][i].plot(d["time"], d[f"probe_{p}_twist"], label=name)
            axs[0][i].set_xlabel("time [s]")
            axs[0][i].set_ylabel(f"accumulated twist at probe {p} [rad]")
            axs[0][i].grid(alpha=0.3)
            axs[0][i].legend(fontsize=8)
        fig.suptitle(args.title)
        fig.tight_layout()
        fig.savefig(args.output + "_twist.png", dpi=120)


if __name__ == "__main__":
    main()
