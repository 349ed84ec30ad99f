#!/usr/bin/env python3
"""What a Taylor bar run (prm/taylor_bar.prm, taylor_bar_ale.prm) gives at
its end: foot radius, length, energy balance, and where the instability
guard stopped it. Shared by benchmarks/taylor_bar_methods.sh and
scripts/plot_taylor_bar_methods.py.

    taylor_bar_results.py row METHOD RESOLUTION RANKS RC WALL_S DATE COMMIT LOAD FORCED DIR
        prints the CSV row of the run in DIR (DIR/monitors.csv, DIR.log)
    taylor_bar_results.py has CSV METHOD RESOLUTION RANKS COMMIT
        exit code 0 if CSV already has that case, 1 if not
    taylor_bar_results.py header
        prints the CSV's header line

The probes of monitors.csv: foot radius = 3.2 mm + probe_foot_ux (the
foot's outer particle at the wall), length = 32.4 mm + probe_top_uz.
"""
import csv
import re
import sys

RADIUS_MM, LENGTH_MM = 3.2, 32.4
# the FE/FV consensus at 80 us, ../shared/reference/README.md (FE
# hexahedra 6.95, F-bar tetrahedra 6.99, FV 6.98 and 7.14 mm)
REFERENCE_RADIUS_MM = 7.0

COLUMNS = ["method", "resolution", "particles", "ranks", "steps",
           "reached_time_us", "status", "wall_s", "foot_radius_mm",
           "length_mm", "radius_error_pct", "energy_balance", "date_utc",
           "commit", "load_avg", "forced"]


def read_monitors(path):
    return [{k: float(v) for k, v in r.items()}
            for r in csv.DictReader(open(path), skipinitialspace=True)]


def foot_radius_mm(row):
    return RADIUS_MM + 1e3 * row["probe_foot_ux"]


def length_mm(row):
    return LENGTH_MM + 1e3 * row["probe_top_uz"]


def energy_balance(rows):
    """(E + numerical and plastic dissipation - external work - E(0)) / E(0)
    at the last row; E(0) without the wall's initial work term (as in
    benchmarks/taylor_bar_ale.sh)."""
    x = rows[-1]
    e0 = rows[0]["total_energy"] - rows[0]["external_work"]
    return (x["total_energy"] + x["accumulated_numerical_dissipation"]
            + x["plastic_dissipation"] - x["external_work"] - e0) / e0


def guard_stop(log):
    """(time [s], step, cause) of the instability guard's stop, or None."""
    m = re.search(r"Instability at t = (\S+) s, step (\d+)"
                  r"(?: \(cause: ([^)]*)\))?", log)
    if m is None:
        return None
    return float(m.group(1)), int(m.group(2)), m.group(3) or "unknown"


def particles(log):
    m = re.search(r"(\d+) particles on", log)
    return m.group(1) if m else ""


def row(method, resolution, ranks, rc, wall, date, commit, load, forced, d):
    log = open(d + ".log").read()
    rows = read_monitors(d + "/monitors.csv")
    x = rows[-1]
    stop = guard_stop(log)
    if rc == "0":
        status, t, steps = "completed", x["time"], int(x["step"])
    elif rc == "3" and stop is not None:
        # the monitors' last row is the last state written before the stop
        t, steps = stop[0], stop[1]
        status = "stopped (" + stop[2].replace(",", ";") + ")"
    else:
        raise SystemExit(f"{d}: exit code {rc} and no guard message: "
                         f"not a result, see {d}.log")
    r = foot_radius_mm(x)
    return ",".join([
        method, resolution, particles(log), ranks, str(steps),
        f"{1e6 * t:.3f}", status, f"{float(wall):.2f}", f"{r:.3f}",
        f"{length_mm(x):.3f}",
        f"{100 * (r - REFERENCE_RADIUS_MM) / REFERENCE_RADIUS_MM:.3f}",
        f"{energy_balance(rows):.2e}", date, commit, load, forced])


def has(path, method, resolution, ranks, commit):
    try:
        lines = [l for l in open(path) if not l.startswith("#")]
    except FileNotFoundError:
        return False
    return any(r["method"] == method and r["resolution"] == resolution
               and r["ranks"] == ranks and r["commit"] == commit
               for r in csv.DictReader(lines))


if __name__ == "__main__":
    if sys.argv[1:2] == ["row"] and len(sys.argv) == 12:
        print(row(*sys.argv[2:]))
    elif sys.argv[1:2] == ["has"] and len(sys.argv) == 7:
        sys.exit(0 if has(*sys.argv[2:]) else 1)
    elif sys.argv[1:2] == ["header"]:
        print(",".join(COLUMNS))
    else:
        sys.exit(__doc__)
