#!/usr/bin/env bash
# Paper-resolution runs of the foundation (Total Lagrangian Godunov SPH) and
# the throughput measurements; results (CSV + PNG) go to doc/results/.
#   benchmarks/foundation.sh            (after ./scripts/install-build-run)
set -euo pipefail
cd "$(dirname "$0")/.."
B=build
OUT=doc/results
mkdir -p "$OUT" /tmp/alesph-bench
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
run() { # name ranks args...
  local name=$1 np=$2; shift 2
  mpirun -np "$np" $B/alesph "$@" --set "G - Output/Directory=/tmp/alesph-bench/$name" \
    --set "G - Output/Write VTU=false" > "/tmp/alesph-bench/$name.log" 2>&1
  cp "/tmp/alesph-bench/$name/monitors.csv" "$OUT/$name.csv"
  grep "reached" "/tmp/alesph-bench/$name.log"
}
for M in M1 M2 M3; do
  run twisting_${M}_np1 1 prm/twisting_column.prm --set "A - Scene/Resolution=$M"
  run rotating_${M}_np1 1 prm/rotating_column.prm --set "A - Scene/Resolution=$M"
done
run twisting_M3_np2 2 prm/twisting_column.prm --set "A - Scene/Resolution=M3"
run rotating_M3_noproj 1 prm/rotating_column.prm --set "A - Scene/Resolution=M3" \
  --set "D - Time/Angular momentum projection=false"

P=scripts/plot_monitors.py
$P $OUT/twisting_M1_np1.csv $OUT/twisting_M2_np1.csv $OUT/twisting_M3_np1.csv \
  $OUT/twisting_M3_np2.csv --labels "M1,M2,M3,M3 2 ranks" \
  --output $OUT/twisting_column --title "Twisting column (TL)"
$P $OUT/rotating_M1_np1.csv $OUT/rotating_M2_np1.csv $OUT/rotating_M3_np1.csv \
  --labels "M1,M2,M3" --output $OUT/rotating_column --title "Rotating column (TL, projection)"
$P $OUT/rotating_M3_np1.csv $OUT/rotating_M3_noproj.csv \
  --labels "projection,no projection" --output $OUT/rotating_projection \
  --title "Rotating column M3"

# throughput: particle-stage updates per second
{
  echo "scene,ranks,particles,stored_pairs,steps,wall_s,updates_per_s,setup"
  for np in 1 2; do
    mpirun -np $np $B/alesph_throughput twisting M3 100
    mpirun -np $np $B/alesph_throughput box 47 10
  done
} > $OUT/throughput.csv
cat $OUT/throughput.csv
