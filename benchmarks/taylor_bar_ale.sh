#!/usr/bin/env bash
# Taylor bar impact (§11.5, Table 5): the paper's ALE with the solved
# material motion (prm/taylor_bar_ale.prm) against total Lagrangian
# (prm/taylor_bar.prm), M1-M3 to 80 us, on NP ranks (default 1).
#   benchmarks/taylor_bar_ale.sh [M1 M2 M3]        NP=2 benchmarks/...
# METHODS=ale reruns ALE only, against the TL runs a previous call left in
# /tmp/alesph-bench (e.g. after a change that leaves TL bit-identical).
# Writes doc/results/taylor_bar_{tl,ale}_M*.csv (monitors, thinned),
# doc/results/taylor_bar_ale.csv (summary) and taylor_bar_ale_*.png.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
NP=${NP:-1}
OUT=doc/results
W=/tmp/alesph-bench
mkdir -p "$OUT" $W
levels=${*:-"M1 M2 M3"}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
summary=$OUT/taylor_bar_ale.csv
[ -f $summary ] || echo "method,resolution,ranks,particles,steps,wall_s,foot_radius_mm,length_mm,initial_energy_J,numerical_dissipation_J,plastic_dissipation_J,wall_work_J,energy_balance_error,dt_ratio_min_20_80us,dt_ratio_mean_20_80us" > $summary
for M in $levels; do
  for method in ${METHODS:-tl ale}; do
    prm=prm/taylor_bar.prm
    [ $method = ale ] && prm=prm/taylor_bar_ale.prm
    d=$W/taylor_bar_${method}_$M
    start=$(date +%s.%N)
    mpirun -np $NP $B/alesph $prm --set "A - Scene/Resolution=$M" \
      --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" > $d.log 2>&1
    end=$(date +%s.%N)
    echo "$method $M: $(echo "$end - $start" | bc) s" >&2
    /usr/bin/python3 scripts/thin_monitors.py $d/monitors.csv $OUT/taylor_bar_${method}_$M.csv
    echo "$d/monitors.csv $start $end $(grep -o "[0-9]* particles on" $d.log | cut -d' ' -f1)" > $d.info
  done
  /usr/bin/python3 - $M $NP $W/taylor_bar_tl_$M $W/taylor_bar_ale_$M "${METHODS:-tl ale}" >> $summary <<'PY'
import csv, sys, bisect
M, NP, tl, ale, methods = sys.argv[1:]
def load(d):
    path, t0, t1, n = open(d + ".info").read().split()
    r = list(csv.DictReader(open(path), skipinitialspace=True))
    return [{k: float(v) for k, v in x.items()} for x in r], float(t1) - float(t0), n
T, wt, nt = load(tl)
tt = [x["time"] for x in T]
for name, d in (("tl", tl), ("ale", ale)):
    if name not in methods.split():
        continue
    R, wall, n = load(d)
    x = R[-1]
    E0 = R[0]["total_energy"] - R[0]["external_work"]
    bal = (x["total_energy"] + x["accumulated_numerical_dissipation"]
           + x["plastic_dissipation"] - x["external_work"] - E0) / E0
    # dt ratio against TL at the same time, over 20-80 us (the last,
    # truncated step excluded)
    ratios = []
    for y in R[1:-1]:
        if 20e-6 <= y["time"] <= 80e-6:
            j = min(max(bisect.bisect_left(tt, y["time"]), 1), len(T) - 2)
            ratios.append(y["dt"] / T[j]["dt"])
    print(f"{name},{M},{NP},{n},{int(x['step'])},{wall:.1f},"
          f"{(3.2e-3 + x['probe_foot_ux']) * 1e3:.3f},"
          f"{(32.4e-3 + x['probe_top_uz']) * 1e3:.3f},{E0:.4f},"
          f"{x['accumulated_numerical_dissipation']:.4f},"
          f"{x['plastic_dissipation']:.4f},{x['external_work']:.4f},{bal:.2e},"
          f"{min(ratios):.3f},{sum(ratios) / len(ratios):.3f}")
PY
  tail -2 $summary >&2
done
/usr/bin/python3 scripts/plot_taylor_bar_ale.py $OUT
