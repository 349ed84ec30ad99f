#!/usr/bin/env bash
# The forming benchmarks of issue 8, ALE (solved motion) against total
# Lagrangian, on NP ranks (default 1):
# - the rapid stretching of a bar (§11.6, Table 6, prm/stretching_bar.prm,
#   thermo-plasticity) at the resolutions given (default M1 M2) to 30 us;
# - coining (§11.7, Table 7, prm/coining.prm) at the resolutions in
#   $COINING (default M1) to 600 us (or until the instability guard stops
#   it: the run's log says when and why).
#   benchmarks/forming.sh [M1 M2 M3]        NP=2 benchmarks/forming.sh
#   COINING="M1 M2 M3" benchmarks/forming.sh M1 M2 M3
#   COINING="M1 M2 M3" benchmarks/forming.sh none  (coining only; the
#   summary and charts then take the stretching runs already in $W)
# Writes doc/results/forming_*.csv (monitors, thinned), forming.csv (the
# summary: end time reached, neck radius, elongation, hottest particle,
# particles in the neck band, energy balance, steps, wall time) and
# forming_*.png (scripts/plot_forming.py; snapshots of the last outputs by
# scripts/render_forming.py when pvbatch and xvfb-run are installed).
set -euo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
NP=${NP:-1}
OUT=doc/results
W=/tmp/alesph-forming
mkdir -p "$OUT" $W
levels=${*:-"M1 M2"}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tl=(--set "C - Discretisation/Formulation=total_lagrangian"
    --set "I - ALE motion/Motion=none")
run() { # name prm resolution extra...
  local name=$1 prm=$2 res=$3
  shift 3
  local d=$W/$name
  rm -rf $d
  local start end
  start=$(date +%s.%N)
  mpirun -np $NP $B/alesph $prm --set "A - Scene/Resolution=$res" \
    --set "G - Output/Directory=$d" "$@" > $d.log 2>&1 || true
  end=$(date +%s.%N)
  echo "$(echo "$end - $start" | bc)" > $d.wall
  echo "$name: $(tail -n 1 $d.log | cut -c1-200)" >&2
}
for M in $levels; do
  [ "$M" = none ] && continue # coining only: benchmarks/forming.sh none
  run stretching_ale_$M prm/stretching_bar.prm $M
  run stretching_tl_$M prm/stretching_bar.prm $M "${tl[@]}"
done
for M in ${COINING:-M1}; do
  run coining_ale_$M prm/coining.prm $M
  run coining_tl_$M prm/coining.prm $M "${tl[@]}"
done
/usr/bin/python3 scripts/plot_forming.py $W $OUT $NP
# snapshots (Debian's paraview + xvfb)
if command -v pvbatch > /dev/null && command -v xvfb-run > /dev/null; then
  xvfb-run -a -s "-screen 0 1600x1200x24" pvbatch scripts/render_forming.py $W $OUT
fi
