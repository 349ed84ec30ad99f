#!/usr/bin/env bash
# Manufactured solution (§11.2, Table 2) convergence study, Mie-Gruneisen,
# relative L2 errors of v, P, theta at t = 1e-3 s over the cube and over its
# interior [0.25, 0.75]^3:
#   - exact Dirichlet data on exterior dummy particles (the prm default),
#     total Lagrangian and ALE (beta = 1e-4 m, T = 1e-3 s);
#   - data on the face particles (one-sided neighbourhoods next to them,
#     boundary-consistent pair vectors), total Lagrangian.
#   benchmarks/manufactured.sh [N ...]          (default 9 17 33 65)
#   FACE_SIZES="9 17 33" for the face-particle runs (their set-up CG does not
#   converge beyond 33^3, doc/ale.md).
#   METHOD=fv: the vertex-centred FV graph instead (doc/fv.md; face data
#   without the boundary-consistent correction, which FV does not need;
#   FACE_SIZES default 9 17 33 65), into manufactured_fv.csv / _fv_*.png.
# Writes doc/results/manufactured.csv and manufactured_*.png.
set -euo pipefail
cd "$(dirname "$0")/.."
B=build
OUT=doc/results
mkdir -p "$OUT" /tmp/alesph-bench
sizes=${*:-"9 17 33 65"}
method=${METHOD:-sph}
if [ "$method" = fv ]; then
  name=manufactured_fv
  face_sizes=${FACE_SIZES:-"9 17 33 65"}
else
  name=manufactured
  face_sizes=${FACE_SIZES:-"9 17 33"}
fi
CSV=$OUT/$name.csv
echo "formulation,boundary,particles_per_side,dx,error_velocity,error_stress,error_temperature,interior_error_velocity,interior_error_stress,interior_error_temperature,wall_s,steps" > $CSV
run() { # formulation boundary n
  local f=$1 bnd=$2 n=$3 consistent=false
  [ "$bnd" = face_particles ] && [ "$method" = sph ] && consistent=true
  local d=/tmp/alesph-bench/mms_${method}_${f}_${bnd}_$n
  local start end
  # a total Lagrangian run refuses the ALE motion of the prm file: drop it
  local prm=prm/manufactured.prm
  if [ "$f" = total_lagrangian ]; then
    prm=/tmp/alesph-bench/manufactured_tl.prm
    sed '/^subsection I - ALE motion/,/^end/d' prm/manufactured.prm > $prm
  fi
  start=$(date +%s.%N)
  $B/alesph $prm --set "C - Discretisation/Method=$method" \
    --set "C - Discretisation/Formulation=$f" \
    --set "A - Scene/Manufactured boundary=$bnd" \
    --set "C - Discretisation/Boundary-consistent pairs=$consistent" \
    --set "E - Box/Particles per direction=$n,$n,$n" \
    --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" > $d.log 2>&1
  end=$(date +%s.%N)
  /usr/bin/python3 - "$f" "$bnd" "$n" "$d/monitors.csv" "$start" "$end" >> $CSV <<'PY'
import csv, sys
f, bnd, n, path, t0, t1 = sys.argv[1:]
r = list(csv.DictReader(open(path), skipinitialspace=True))[-1]
print(f"{f},{bnd},{n},{1/(int(n)-1)},{r['l2_error_velocity']},{r['l2_error_stress']},"
      f"{r['l2_error_temperature']},{r['l2_region_error_velocity']},"
      f"{r['l2_region_error_stress']},{r['l2_region_error_temperature']},"
      f"{float(t1)-float(t0):.2f},{r['step']}")
PY
  tail -1 $CSV
}
for f in total_lagrangian ale; do
  for n in $sizes; do run $f dummy_particles $n; done
done
for n in $face_sizes; do run total_lagrangian face_particles $n; done
/usr/bin/python3 scripts/plot_manufactured.py $CSV $OUT/$name
