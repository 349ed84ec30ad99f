#!/usr/bin/env bash
# The 1D piston of coining's material (doc/ale_plasticity.md, "Coining"):
# a column 1.25 x 10 x 0.625 mm (5 x 33 x 3 particles, coining M1's
# spacing 0.3125 mm) on rollers at every side face and at y = 0, its top
# face y = 0.01 driven at [0, -10, 0] m/s as coining's tool, Table 7's
# Hencky plasticity (E = 1 MPa: the piston at Mach 0.8), total Lagrangian,
# to 600 us, once per Reconstruction. Prints how far each run gets and why
# it stopped, and the state of the column's centre line at the last output
# (position gaps against J of F). Writes doc/results/coining_piston.txt.
#   benchmarks/coining_piston.sh
set -euo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
W=/tmp/alesph-piston
OUT=doc/results/coining_piston.txt
mkdir -p $W doc/results
F="E - Box"
common=(--set "A - Scene/Scene=box"
  --set "$F/Lower corner=0, 0, 0" --set "$F/Upper corner=0.00125, 0.01, 0.000625"
  --set "$F/Particles per direction=5, 33, 3"
  --set "$F/Face x-/Condition=roller" --set "$F/Face x+/Condition=roller"
  --set "$F/Face z-/Condition=roller" --set "$F/Face z+/Condition=roller"
  --set "$F/Face y-/Condition=roller" --set "$F/Face y+/Condition=velocity"
  --set "$F/Face y+/Velocity=0; -10; 0"
  --set "B - Material/Model=hencky_plasticity" --set "B - Material/Density=8930"
  --set "B - Material/Young's modulus=1e6" --set "B - Material/Poisson's ratio=0.3"
  --set "B - Material/Yield stress=250" --set "B - Material/Hardening modulus=1000"
  --set "D - Time/End time=600e-6" --set "G - Output/Output interval=50e-6")
{
  echo "# $(date -u +%F\ %H:%M) UTC, $(uname -n), $(git rev-parse --short HEAD), 1 rank"
  for r in linear linear_limited constant; do
    rm -rf $W/$r
    $B/alesph "${common[@]}" --set "C - Discretisation/Reconstruction=$r" \
      --set "G - Output/Directory=$W/$r" > $W/$r.log 2>&1 || true
    echo "Reconstruction = $r: $(grep -E '^alesph: reached|^Error' $W/$r.log | cut -c1-240)"
    /usr/bin/python3 scripts/piston_column.py $W/$r
  done
} | tee $OUT
