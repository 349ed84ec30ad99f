#!/usr/bin/env bash
# The box of benchmarks/large_runs.cc (unit cube, N^3 particles, free faces,
# sine initial velocity, total Lagrangian neo-Hookean) run by the
# application for STEPS steps on R ranks, monitors every step, the peak RSS
# of each rank from /usr/bin/time (doc/large_runs.md: the 5e6 box and the
# 1-rank / 2-rank comparisons).
#
#   benchmarks/large_box_monitors.sh ALESPH R N [STEPS] [OUTDIR]
#
# Compare two runs with:

set -euo pipefail
bin=$(readlink -f "$1")
ranks=$2
n=$3
steps=${4:-10}
out=${5:-large-box-$n-np$ranks}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
free -m | awk '/Mem:/{print "available MB before:", $7}'
mpirun -np "$ranks" /usr/bin/time -f "rank peak RSS kB %M, elapsed %e s" "$bin" \
  --set "G - Output/Write VTU=false" --set "D - Time/End time=1e9" \
  --set "D - Time/Maximum steps=$steps" \
  --set "A - Scene/Scene=box" --set "E - Box/Lower corner=0, 0, 0" \
  --set "E - Box/Upper corner=1, 1, 1" \
  --set "E - Box/Particles per direction=$n, $n, $n" \
  --set "E - Box/Initial velocity=sin(pi*y); sin(pi*z); sin(pi*x)" \
  --set "G - Output/Directory=$out"
