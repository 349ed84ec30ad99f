#!/usr/bin/env bash
# The Taylor bar ALE's energy balance over time (issue 21 item 2), M1-M3 to
# 80 us, with three settings of prm/taylor_bar_ale.prm:
#   paper    the paper's: Plastic remap energy = free (and the code's
#            defaults Volumetric convection energy = free, Boundary-
#            consistent pairs = false)
#   prm      the prm file as it is (the consistent remap, ours)
#   options  the prm file and two more options of ours: Volumetric
#            convection energy = consistent, Boundary-consistent pairs
#            = true
#   multirate  the prm file with D - Time/Time stepping = multirate (ours)
# The balance has the returns' loss after the remaps (remap_return_loss)
# in it since 2026-12-24 (doc/ale_plasticity.md, "The return after the
# remap").
# Runs on NP ranks (default 1) into W (default /tmp/alesph-balance); a run
# whose monitors.csv already reaches 80 us is not repeated. Writes
# doc/results/taylor_bar_ale_balance.csv (the last row of each run) and
# doc/results/taylor_bar_ale_balance.png.
#   benchmarks/taylor_bar_ale_balance.sh [M1 M2 M3]
set -euo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
NP=${NP:-1}
W=${W:-/tmp/alesph-balance}
mkdir -p "$W"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
levels=${*:-"M1 M2 M3"}
for M in $levels; do
  for v in paper prm options multirate; do
    d=$W/${v}_$M
    if [ -f $d/monitors.csv ] && tail -n1 $d/monitors.csv | grep -q "^8.0000000000e-05"; then
      continue
    fi
    extra=()
    case $v in
      paper) extra=(--set "I - ALE motion/Plastic remap energy=free") ;;
      options) extra=(--set "I - ALE motion/Volumetric convection energy=consistent"
                      --set "C - Discretisation/Boundary-consistent pairs=true") ;;
      multirate) extra=(--set "D - Time/Time stepping=multirate") ;;
    esac
    mpirun -np $NP $B/alesph prm/taylor_bar_ale.prm \
      --set "A - Scene/Resolution=$M" --set "G - Output/Write VTU=false" \
      --set "G - Output/Directory=$d" "${extra[@]}" > $d.log 2>&1
    echo "$v $M done" >&2
  done
done
/usr/bin/python3 scripts/plot_taylor_bar_ale_balance.py "$W" doc/results
