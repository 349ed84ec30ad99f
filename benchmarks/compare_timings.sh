#!/usr/bin/env bash
# Idle-machine timings of two builds (session 7): OLD and NEW build directories side by
# side (alternated), then the NEW binary alone on the M3 targets.
#   benchmarks/compare_timings.sh OLD_DIR NEW_DIR OUT_DIR   (run it on an idle machine)
#   SKIP_M2=1 benchmarks/compare_timings.sh ...             (without part 4)
set -uo pipefail
old=$(readlink -f "$1") new=$(readlink -f "$2")
mkdir -p "$3"
out=$(readlink -f "$3")
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd "$(dirname "$0")/.."
log=$out/final_measure.log
echo "start $(date -u +%FT%TZ) load $(cut -d' ' -f1-3 /proc/loadavg)" | tee $log
T() { /usr/bin/time -f "%e wall %U user %S sys" "$@"; }

# 1. stage throughput at 47^3, tl and ale-thermal, 1 and 2 ranks, alternated
for form in tl ale-thermal tl-plastic; do
  for ranks in 1 2; do
    for rep in 1 2; do
      for b in $old $new; do
        line=$(mpirun -np $ranks $b/alesph_throughput box 47 10 $form | tail -1)
        echo "throughput $form np$ranks rep$rep $b: $line" | tee -a $log
      done
    done
  done
done

# 2. twisting column M3 whole process, 1 and 2 ranks, alternated
for ranks in 1 2; do
  for rep in 1 2; do
    for b in $old $new; do
      w=$( { T mpirun -np $ranks $b/alesph prm/twisting_column.prm \
        --set "A - Scene/Resolution=M3" --set "G - Output/Write VTU=false" \
        --set "G - Output/Directory=/tmp/fm_tw" >/dev/null; } 2>&1 | tail -1)
      echo "twisting M3 np$ranks rep$rep $b: $w" | tee -a $log
    done
  done
done

# 4. Taylor bar at the prm files' resolution (M2) TL and ALE, 2 ranks,
# alternated (SKIP_M2=1 leaves it out: 6-7 min)
for prm in $([ "${SKIP_M2:-0}" = 1 ] || echo taylor_bar taylor_bar_ale); do
  for b in $old $new; do
    w=$( { T mpirun -np 2 $b/alesph prm/$prm.prm \
      --set "G - Output/Write VTU=false" \
      --set "G - Output/Directory=/tmp/fm_$prm" >/dev/null; } 2>&1 | tail -1)
    echo "$prm M2 np2 $b: $w" | tee -a $log
  done
done

# 5. Taylor bar M3 TL and ALE, 2 ranks, NEW only (the issue-10 targets)
for prm in taylor_bar taylor_bar_ale; do
  w=$( { T mpirun -np 2 $new/alesph prm/$prm.prm --set "A - Scene/Resolution=M3" \
    --set "G - Output/Write VTU=false" \
    --set "G - Output/Directory=$out/${prm}_M3" > $out/${prm}_M3.log; } 2>&1 | tail -1)
  echo "$prm M3 np2 $new: $w steps $(tail -1 $out/${prm}_M3/monitors.csv | cut -d, -f2)" | tee -a $log
done
echo "end $(date -u +%FT%TZ)" | tee -a $log
