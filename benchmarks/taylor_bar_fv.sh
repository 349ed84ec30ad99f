#!/usr/bin/env bash
# Taylor bar impact (§11.5, Table 5) with the vertex-centred FV path
# (C - Discretisation/Method = fv, doc/fv.md): prm/taylor_bar.prm (total
# Lagrangian) and prm/taylor_bar_ale.prm (ALE, solved motion), to 80 us,
# on NP ranks (default 1), against the SPH runs of the same prm files in
# doc/results/taylor_bar_ale.csv and taylor_bar_{tl,ale}_M*.csv.
#   benchmarks/taylor_bar_fv.sh [M1 M2 M3]        NP=2 benchmarks/...
# Extra --set options for every run: SETS="D - Time/CFL=0.7" ...
# Writes doc/results/taylor_bar_fv_{tl,ale}_M*.csv (monitors, thinned),
# doc/results/taylor_bar_fv.csv (summary, one row per run; a run the
# instability guard stops has its time and cause) and taylor_bar_fv.png.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
NP=${NP:-1}
OUT=doc/results
W=/tmp/alesph-bench
mkdir -p "$OUT" $W
levels=${*:-"M1 M2 M3"}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
summary=$OUT/taylor_bar_fv.csv
[ -f $summary ] || echo "method,resolution,ranks,nodes,cfl,steps,end_time_us,status,foot_radius_mm,length_mm,numerical_dissipation_J,plastic_dissipation_J,energy_balance_error" > $summary
extra=()
if [ -n "${SETS:-}" ]; then
  IFS='|' read -ra sets <<< "$SETS"
  for s in "${sets[@]}"; do extra+=(--set "$s"); done
fi
for M in $levels; do
  for method in tl ale; do
    prm=prm/taylor_bar.prm
    [ $method = ale ] && prm=prm/taylor_bar_ale.prm
    d=$W/taylor_bar_fv_${method}_$M
    status=completed
    nice mpirun -np $NP $B/alesph $prm --set "A - Scene/Resolution=$M" \
      --set "C - Discretisation/Method=fv" \
      --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" \
      "${extra[@]}" > $d.log 2>&1 || status=$(grep -o "Instability.*particle" $d.log | head -1 | tr ',' ';')
    echo "fv $method $M: $status" >&2
    /usr/bin/python3 scripts/thin_monitors.py $d/monitors.csv $OUT/taylor_bar_fv_${method}_$M.csv
    /usr/bin/python3 - $method $M $NP "$status" $d >> $summary <<'PY'
import csv, re, sys
method, M, NP, status, d = sys.argv[1:]
log = open(d + ".log").read()
n = re.search(r"(\d+) particles on", log).group(1)
prm = open(d + "/parameters.prm").read()
cfl = re.search(r"set CFL\s*=\s*(\S+)", prm).group(1)
R = [{k: float(v) for k, v in x.items()}
     for x in csv.DictReader(open(d + "/monitors.csv"), skipinitialspace=True)]
x = R[-1]
E0 = R[0]["total_energy"] - R[0]["external_work"]
bal = (x["total_energy"] + x["accumulated_numerical_dissipation"]
       + x["plastic_dissipation"] - x["external_work"] - E0) / E0
print("%s,%s,%s,%s,%s,%d,%.2f,%s,%.3f,%.3f,%.4f,%.4f,%.2e" % (
    method, M, NP, n, cfl, int(x["step"]), 1e6 * x["time"], status,
    3.2 + 1e3 * x["probe_foot_ux"], 32.4 + 1e3 * x["probe_top_uz"],
    x["accumulated_numerical_dissipation"], x["plastic_dissipation"], bal))
PY
  done
done
/usr/bin/python3 - $OUT <<'PY'
import csv, glob, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
out = sys.argv[1]
fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
def load(p):
    return [{k: float(v) for k, v in x.items()}
            for x in csv.DictReader(open(p), skipinitialspace=True)]
for method, sph in (("tl", "taylor_bar_tl_%s.csv"), ("ale", "taylor_bar_ale_%s.csv")):
    for M, ls in (("M1", ":"), ("M2", "--"), ("M3", "-")):
        for label, path, c in (("SPH", os.path.join(out, sph % M), "C0" if method == "tl" else "C1"),
                               ("FV", os.path.join(out, "taylor_bar_fv_%s_%s.csv" % (method, M)),
                                "C2" if method == "tl" else "C3")):
            if not os.path.exists(path):
                continue
            R = load(path)
            t = [1e6 * r["time"] for r in R]
            ax[0].plot(t, [3.2 + 1e3 * r["probe_foot_ux"] for r in R], ls, color=c,
                       label="%s %s %s" % (label, method.upper(), M))
            ax[1].plot(t, [32.4 + 1e3 * r["probe_top_uz"] for r in R], ls, color=c)
for a, name, lo, hi in ((ax[0], "foot radius [mm]", 6.95, 7.14), (ax[1], "length [mm]", 21.4, 21.7)):
    a.axhspan(lo, hi, color="0.85", zorder=0)
    a.set_xlabel("t [us]")
    a.set_ylabel(name)
ax[0].legend(fontsize=7, ncol=2)
ax[0].set_title("grey: reference range (FE/FV, ../shared/reference)", fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "taylor_bar_fv.png"), dpi=120)
PY
