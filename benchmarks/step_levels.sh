#!/usr/bin/env bash
# What multirate time stepping could gain (issue 22, item 1): runs the
# Taylor bar (total Lagrangian and ALE, M1-M3), the necking bar and coining
# (ALE and TL, M1-M2) with D - Time/Step level statistics = true, which
# writes every step the particles' smallest own stable step and the gain of
# ideal power-of-two levels (N / sum_a 2^-l_a), then summarises and charts
# them (benchmarks/step_levels.py): doc/results/step_levels.csv and
# doc/results/step_levels.png.
#
#   benchmarks/step_levels.sh [BUILD_DIR] [RESOLUTIONS]    (default build, "M1 M2 M3")
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
resolutions=${2:-"M1 M2 M3"}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=${STEP_LEVELS_WORK:-/tmp/alesph-step-levels}
mkdir -p "$work"
common=(--set "D - Time/Step level statistics=true" --set "G - Output/Write VTU=false")
run() { # name prm resolution [extra --set ...]
  local name=$1 prm=$2 res=$3
  shift 3
  local dir="$work/${name}_$res"
  rm -rf "$dir"
  local t0=$(date +%s.%N)
  "$build/alesph" "$prm" --set "A - Scene/Resolution=$res" "${common[@]}" \
    --set "G - Output/Directory=$dir" "$@" > "$dir.log" 2>&1 || true
  local t1=$(date +%s.%N)
  echo "$name $res $(echo "$t1 - $t0" | bc) s: $(grep -m1 -E 'reached|Error' "$dir.log" | cut -c1-100)"
}
for res in $resolutions; do
  run taylor_bar_tl prm/taylor_bar.prm "$res"
  run taylor_bar_ale prm/taylor_bar_ale.prm "$res"
done
for res in $(echo "$resolutions" | tr ' ' '\n' | grep -v M3); do
  run necking_ale prm/stretching_bar.prm "$res"
  run necking_tl prm/stretching_bar.prm "$res" \
    --set "C - Discretisation/Formulation=total_lagrangian" --set "I - ALE motion/Motion=none"
  run coining_ale prm/coining.prm "$res"
  run coining_tl prm/coining.prm "$res" \
    --set "C - Discretisation/Formulation=total_lagrangian" --set "I - ALE motion/Motion=none"
done
/usr/bin/python3 benchmarks/step_levels.py "$work" doc/results/step_levels.csv doc/results/step_levels.png
