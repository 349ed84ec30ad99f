#!/usr/bin/env python3
"""The Taylor bar chart of benchmarks/taylor_bar_methods.sh (issue 25, item
4): |foot radius - 7.0 mm| / 7.0 mm at 80 us against the whole process's
wall time, one line per method and rank count (filled markers and solid
lines: 1 rank; open markers and dashed lines: 2 ranks; M1-M3 connected), a
run the instability guard stopped (CTLF) crossed, its radius the last one
before the stop and its 1-rank points labelled with the time reached, and
the peers' points. A radius above 7.0 mm is labelled so (the error is an
absolute value).

    scripts/plot_taylor_bar_methods.py [CSV [PNG]]
    (default doc/results/taylor_bar_methods.csv and .png)

Of each (method, resolution, ranks), the CSV's last row is drawn.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from taylor_bar_results import REFERENCE_RADIUS_MM  # noqa: E402

# The peers, from ../shared/reference/README.md (outside this repository),
# "Copper Taylor bar, 227 m/s": the foot radius at particle centres at
# 80 us from its LAMMPS smd/tlsph table (2080 / 7680 / 30800 particles,
# full bar) and its SPHinXsys paragraph, and the whole-process wall times
# to 80 us from its table of peers' wall times on this project's 2-core
# machine kind (idle, one run each), with their dates. The README's other
# SPHinXsys row (about 38 s, 2026-12-15, radius 5.92 mm) is the older,
# not whole-process measurement and is left out.
# (code, particles, ranks, wall [s], foot radius [mm], date)
PEERS = [
    ("LAMMPS smd/tlsph", 2080, 1, 21.2, 4.35, "2026-12-21"),
    ("LAMMPS smd/tlsph", 7680, 1, 130.0, 4.58, "2026-12-21"),
    ("LAMMPS smd/tlsph", 7680, 2, 89.3, 4.58, "2026-12-21"),
    ("LAMMPS smd/tlsph", 30800, 1, 753.7, 5.47, "2026-12-12"),
    ("SPHinXsys test_3d_taylor_bar", 4076, 1, 47.6, 5.98, "2026-12-21"),
]
# the FE/FV reference values of the same README (6.95, 6.98, 6.99, 7.14 mm)
REFERENCES_MM = [6.95, 6.98, 6.99, 7.14]

METHODS = {  # name: (label, colour, marker)
    "tl_sph": ("TL SPH", "C0", "o"),
    "ale_sph": ("ALE SPH (solved motion)", "C1", "s"),
    "ctlf": ("CTLF (classical TL SPH)", "C2", "^"),
    "tl_fv": ("TL FV", "C3", "D"),
    "ale_fv": ("ALE FV (solved motion)", "C4", "v"),
    "tl_sph_multirate": ("TL SPH, multirate (ours)", "C9", "P"),
    "tl_fv_multirate": ("TL FV, multirate (ours)", "C6", "X"),
}
LEVELS = ["M1", "M2", "M3"]


def error_pct(radius):
    return 100 * abs(radius - REFERENCE_RADIUS_MM) / REFERENCE_RADIUS_MM


def started_loaded(row):
    """Whether the run started on a busy machine: its load_avg field is
    "busy B load L1 L5 L15" (B the CPUs' busy fraction over 3 s, above
    0.05), or, in rows before that field, a 1-minute load above 0.5."""
    words = row["load_avg"].split()
    if words[:1] == ["busy"]:
        try:
            return float(words[1]) > 0.05
        except (IndexError, ValueError):
            # not measured (the 2026-12-23 set, an awk bug; its runs ran
            # back to back with nothing else on the machine: doc/comparison.md)
            return False
    return float(words[0]) > 0.5


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "doc/results/taylor_bar_methods.csv"
    png = sys.argv[2] if len(sys.argv) > 2 else os.path.splitext(src)[0] + ".png"
    rows = {}
    for r in csv.DictReader(l for l in open(src) if not l.startswith("#")):
        rows[(r["method"], r["resolution"], r["ranks"])] = r  # the last one
    rows = list(rows.values())

    fig, ax = plt.subplots(figsize=(10, 8))
    errors = []
    for method, (label, colour, marker) in METHODS.items():
        for ranks in ("1", "2"):
            pts = sorted((r for r in rows
                          if r["method"] == method and r["ranks"] == ranks),
                         key=lambda r: LEVELS.index(r["resolution"])
                         if r["resolution"] in LEVELS else 99)
            if not pts:
                continue
            x = [float(r["wall_s"]) for r in pts]
            y = [error_pct(float(r["foot_radius_mm"])) for r in pts]
            errors += y
            stopped = [not r["status"].startswith("completed") for r in pts]
            ax.plot(x, y, color=colour, lw=1.2,
                    ls=(":" if all(stopped) else "-") if ranks == "1"
                    else (0, (4, 2)),
                    marker=marker, ms=7,
                    mfc=colour if ranks == "1" else "white", mec=colour,
                    label=f"{label}, {ranks} rank{'s' if ranks != '1' else ''}")
            for r, xi, yi, s in zip(pts, x, y, stopped):
                text = r["resolution"]
                if float(r["foot_radius_mm"]) > REFERENCE_RADIUS_MM:
                    text += f" (> {REFERENCE_RADIUS_MM} mm)"
                if s:
                    ax.plot(xi, yi, "x", color="k", ms=11, mew=1.2)
                    text += f" stopped at {float(r['reached_time_us']):.1f} us"
                if ranks == "1":  # the 2-rank points: the CSV
                    ax.annotate(text, (xi, yi), textcoords="offset points",
                                xytext=(6, 4), fontsize=7, color=colour)

    for code, marker, colour in (("LAMMPS smd/tlsph", "*", "0.25"),
                                 ("SPHinXsys test_3d_taylor_bar", "P", "C5")):
        for ranks in (1, 2):
            pts = [p for p in PEERS if p[0] == code and p[2] == ranks]
            if not pts:
                continue
            x = [p[3] for p in pts]
            y = [error_pct(p[4]) for p in pts]
            errors += y
            ax.plot(x, y, color=colour, lw=0.8, ls="-" if ranks == 1 else "--",
                    marker=marker, ms=11, mfc=colour if ranks == 1 else "white",
                    mec=colour,
                    label=f"peer: {code} (full-bar particles, date at the "
                          f"points), {ranks} "
                          f"{'core' if code.startswith('SPH') else 'rank'}"
                          f"{'s' if ranks != 1 else ''}, "
                          "this 2-core machine kind")
            for p, xi, yi in zip(pts, x, y):
                ax.annotate(f"{p[1]}, {p[5]}", (xi, yi),
                            textcoords="offset points",
                            xytext=(7, 3 if ranks == 1 else -11), fontsize=7,
                            color=colour)

    # the references' own spread about the 7.0 mm consensus
    inner = max(error_pct(r) for r in REFERENCES_MM if r < 7.05)
    outer = max(error_pct(r) for r in REFERENCES_MM)
    low = min(0.05, 0.5 * min(e for e in errors if e > 0)) if errors else 0.05
    ax.axhspan(low / 10, outer, color="0.93", zorder=0)
    ax.axhspan(low / 10, inner, color="0.82", zorder=0)
    ax.text(0.01, inner * 0.8, "FE/FV references 6.95-6.99 mm", fontsize=7,
            ha="left", va="top", transform=ax.get_yaxis_transform())
    ax.text(0.01, outer * 0.9, "FV (solids4foam, axisymmetric) 7.14 mm",
            fontsize=7, ha="left", va="top",
            transform=ax.get_yaxis_transform())
    ax.set_xscale("log")
    walls = [float(r["wall_s"]) for r in rows] + [p[3] for p in PEERS]
    ax.set_xlim(min(walls) / 1.6, max(walls) * 2.2)
    ax.set_yscale("log")
    ax.set_ylim(low, 100)
    ax.set_xlabel("wall time, whole process (mpirun alesph, or the peer's "
                  "run) [s]")
    ax.set_ylabel(f"|foot radius - {REFERENCE_RADIUS_MM} mm| / "
                  f"{REFERENCE_RADIUS_MM} mm at 80 us [%]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.1),
              ncol=2)

    commits = sorted({r["commit"] for r in rows})
    dates = sorted(r["date_utc"] for r in rows)
    loaded = [r for r in rows if r["forced"] == "1" or started_loaded(r)]
    title = ("Taylor bar (§11.5, Table 5), 227 m/s, quarter bar: foot radius "
             f"error against the {REFERENCE_RADIUS_MM} mm FE/FV consensus")
    note = (f"alesph: commit {', '.join(commits)}, {dates[0]} - {dates[-1]}"
            if rows else "alesph: no runs yet")
    note += ("; peers' radii at particle centres (SPHinXsys' sit about "
             "0.3 mm inside its surface)")
    if loaded:
        note += (f"\nLOADED MACHINE ({len(loaded)} of {len(rows)} runs "
                 "started on busy CPUs or forced): these wall times are not "
                 "timings")
    ax.set_title(title + "\n" + note, fontsize=8,
                 color="C3" if loaded else "k")
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    print("wrote", png)


if __name__ == "__main__":
    main()
