#!/usr/bin/env bash
# Taylor bar impact (§11.5, Table 5), total Lagrangian, Hencky von Mises
# plasticity with linear hardening, M1-M3 to 80 us; foot radius and length
# against the reference numbers of ../shared/reference/README.md.
#   benchmarks/taylor_bar.sh [M1 M2 M3]
# Writes doc/results/taylor_bar_*.csv, taylor_bar.csv and taylor_bar_*.png.
set -euo pipefail
cd "$(dirname "$0")/.."
B=build
OUT=doc/results
mkdir -p "$OUT" /tmp/alesph-bench
levels=${*:-"M1 M2 M3"}
echo "resolution,particles,steps,wall_s,foot_radius_mm,length_mm,initial_energy_J,numerical_dissipation_J,plastic_dissipation_J,energy_balance_error" > $OUT/taylor_bar.csv
for M in $levels; do
  d=/tmp/alesph-bench/taylor_bar_$M
  start=$(date +%s.%N)
  $B/alesph prm/taylor_bar.prm --set "A - Scene/Resolution=$M" \
    --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" > $d.log 2>&1
  end=$(date +%s.%N)
  # one row per step is too much for the repository: keep about 400
  /usr/bin/python3 scripts/thin_monitors.py $d/monitors.csv $OUT/taylor_bar_$M.csv
  particles=$(grep -o "[0-9]* particles on" $d.log | cut -d' ' -f1)
  /usr/bin/python3 - "$M" "$particles" "$d/monitors.csv" "$start" "$end" >> $OUT/taylor_bar.csv <<'PY'
import csv, sys
M, n, path, t0, t1 = sys.argv[1:]
r = list(csv.DictReader(open(path), skipinitialspace=True))
x, E0 = r[-1], float(r[0]["total_energy"])
bal = (float(x["total_energy"]) + float(x["accumulated_numerical_dissipation"])
       + float(x["plastic_dissipation"]) - E0) / E0
print(f"{M},{n},{x['step']},{float(t1)-float(t0):.1f},"
      f"{(3.2e-3 + float(x['probe_foot_ux'])) * 1e3:.3f},"
      f"{(32.4e-3 + float(x['probe_top_uz'])) * 1e3:.3f},{E0:.4f},"
      f"{float(x['accumulated_numerical_dissipation']):.4f},"
      f"{float(x['plastic_dissipation']):.4f},{bal:.2e}")
PY
  tail -1 $OUT/taylor_bar.csv
done
/usr/bin/python3 scripts/plot_taylor_bar.py $OUT
