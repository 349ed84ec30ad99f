#!/usr/bin/env bash
# Issue 3 benchmarks run so far: translation patch test (§11.1, Fig. 3) with
# the complete and the reduced ALE systems, and the twisting column (§11.4)
# with the prescribed ALE motion for beta in {0, 0.01, 0.015, 0.02} m at M3,
# against the total Lagrangian form, plus M1-M3 at beta = 0.02 m (Figs. 11,
# 12), and the rotating column (§11.3) with ALE motion, M1-M3, with and
# without the momentum projection (Fig. 7). Results: doc/results/ale_*.csv
# and PNG charts.
set -euo pipefail
cd "$(dirname "$0")/.."
B=build
OUT=doc/results
mkdir -p "$OUT" /tmp/alesph-bench
run() { # name args...
  local name=$1; shift
  $B/alesph "$@" --set "G - Output/Directory=/tmp/alesph-bench/$name" \
    --set "G - Output/Write VTU=false" > "/tmp/alesph-bench/$name.log" 2>&1 || true
  cp "/tmp/alesph-bench/$name/monitors.csv" "$OUT/$name.csv"
  grep -E "reached|Error" "/tmp/alesph-bench/$name.log" | cut -c1-160
}
for f in ale ale_without_J ale_without_F_J; do
  run ale_patch_$f prm/translation_patch.prm --set "C - Discretisation/Formulation=$f"
done
for b in 0 0.01 0.015 0.02; do
  run ale_twisting_M3_beta$b prm/twisting_column_ale.prm --set "I - ALE motion/Amplitude=$b"
done
for M in M1 M2; do
  run ale_twisting_${M}_beta0.02 prm/twisting_column_ale.prm --set "A - Scene/Resolution=$M"
done
for M in M1 M2 M3; do
  run ale_rotating_$M prm/rotating_column_ale.prm --set "A - Scene/Resolution=$M"
done
run ale_rotating_M3_noproj prm/rotating_column_ale.prm --set "A - Scene/Resolution=M3" \
  --set "D - Time/Angular momentum projection=false"
/usr/bin/python3 scripts/plot_ale.py "$OUT"
P=scripts/plot_monitors.py
$P $OUT/ale_rotating_M1.csv $OUT/ale_rotating_M2.csv $OUT/ale_rotating_M3.csv \
  --labels "M1,M2,M3" --output $OUT/ale_rotating --title "Rotating column, ALE (beta = 0.02 m), projection"
$P $OUT/ale_rotating_M3.csv $OUT/ale_rotating_M3_noproj.csv \
  --labels "projection,no projection" --output $OUT/ale_rotating_projection \
  --title "Rotating column M3, ALE"
