#!/usr/bin/env bash
# Manufactured solution (§11.2, Table 2) convergence study, total Lagrangian
# and ALE (beta = 1e-4 m, T = 1e-3 s), Mie-Gruneisen, boundary-consistent
# pair vectors, relative L2 errors of v, P, theta at t = 1e-3 s over the
# cube and over its interior [0.25, 0.75]^3.
#   benchmarks/manufactured.sh [N ...]     (default 9 17 33 65)
# Writes doc/results/manufactured.csv and manufactured_*.png.
set -euo pipefail
cd "$(dirname "$0")/.."
B=build
OUT=doc/results
mkdir -p "$OUT" /tmp/alesph-bench
sizes=${*:-"9 17 33 65"}
echo "formulation,particles_per_side,dx,error_velocity,error_stress,error_temperature,interior_error_velocity,interior_error_stress,interior_error_temperature,wall_s,steps" > $OUT/manufactured.csv
for f in total_lagrangian ale; do
  for n in $sizes; do
    d=/tmp/alesph-bench/mms_${f}_$n
    start=$(date +%s.%N)
    $B/alesph prm/manufactured.prm --set "C - Discretisation/Formulation=$f" \
      --set "E - Box/Particles per direction=$n,$n,$n" \
      --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" > $d.log 2>&1
    end=$(date +%s.%N)
    /usr/bin/python3 - "$f" "$n" "$d/monitors.csv" "$start" "$end" >> $OUT/manufactured.csv <<'PY'
import csv, sys
f, n, path, t0, t1 = sys.argv[1:]
r = list(csv.DictReader(open(path), skipinitialspace=True))[-1]
print(f"{f},{n},{1/(int(n)-1)},{r['l2_error_velocity']},{r['l2_error_stress']},"
      f"{r['l2_error_temperature']},{r['l2_region_error_velocity']},"
      f"{r['l2_region_error_stress']},{r['l2_region_error_temperature']},"
      f"{float(t1)-float(t0):.2f},{r['step']}")
PY
    tail -1 $OUT/manufactured.csv
  done
done
/usr/bin/python3 scripts/plot_manufactured.py $OUT/manufactured.csv $OUT/manufactured
