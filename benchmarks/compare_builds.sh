#!/usr/bin/env bash
# Equivalence of two builds: runs every prm file in prm/ (and the variants the
# benchmarks use: reduced ALE systems, reconstructions, boundary-consistent
# pairs, 2 ranks; the solved ALE motion of the Taylor bar, coining and the
# stretching bar to at most 20 us) with an OLD and a NEW alesph binary and compares the
# monitors.csv columns they both write (columns only one of them writes are
# named in the table). A refactoring must leave them equal to 1e-12
# relative: the difference of a column over the largest magnitude in it, or
# in its x/y/z group for vector monitors (the components of the angular
# momentum that vanish by symmetry are measured against the one that does
# not). The linear momentum of a free body is zero up to round-off; for
# those cases the table gives the body's momentum scale sum_a Omega_a |p_a|
# (rotating column: rho V |v| ~ 1100 kg/m^3 x 6 m^3 x 50 m/s ~ 3e5 kg m/s),
# against which the linear momentum columns are compared. Moving code between translation units changes
# where -ffp-contract=fast fuses multiply-adds, so bit-identity is not
# expected; round-off (1e-15 relative) is. A run that the instability guard
# stops (exit code 3, e.g. the reduced ALE system on the patch test) must
# stop at the same step with the same monitors.
#
#   benchmarks/compare_builds.sh OLD/alesph NEW/alesph [TOLERANCE] [--quick]
#
# --quick caps every run at 60 steps (for iterating during a refactoring);
# without it the prm files run to their end times. Writes a table to stdout
# and exits non-zero when some column differs by more than TOLERANCE.
set -euo pipefail
cd "$(dirname "$0")/.."
old=$(readlink -f "$1")
new=$(readlink -f "$2")
tol=${3:-1e-12}
quick=""
for a in "$@"; do [ "$a" = "--quick" ] && quick=1; done
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d /tmp/alesph-compare.XXXXXX)

# name | ranks | prm | extra --set assignments (';'-separated) | momentum
# scale [kg m/s] of a free body (else the columns' own magnitude)
cases=(
  "box|1|prm/box.prm|"
  "manufactured|1|prm/manufactured.prm|"
  "manufactured_face|1|prm/manufactured.prm|A - Scene/Manufactured boundary=face_particles;C - Discretisation/Boundary-consistent pairs=true"
  "manufactured_ale|1|prm/manufactured.prm|C - Discretisation/Formulation=ale"
  "rotating|1|prm/rotating_column.prm||3e5"
  "rotating_ale|1|prm/rotating_column_ale.prm||3e5"
  "rotating_ale_np2|2|prm/rotating_column_ale.prm||3e5"
  "taylor_bar|1|prm/taylor_bar.prm|"
  "taylor_bar_np2|2|prm/taylor_bar.prm|D - Time/End time=2e-5"
  "patch|1|prm/translation_patch.prm|"
  "patch_without_J|1|prm/translation_patch.prm|C - Discretisation/Formulation=ale_without_J"
  "patch_without_F_J|1|prm/translation_patch.prm|C - Discretisation/Formulation=ale_without_F_J"
  "twisting|1|prm/twisting_column.prm|"
  "twisting_np2|2|prm/twisting_column.prm|A - Scene/Resolution=M2"
  "twisting_limited|1|prm/twisting_column.prm|C - Discretisation/Reconstruction=linear_limited"
  "twisting_constant|1|prm/twisting_column.prm|C - Discretisation/Reconstruction=constant"
  "twisting_ale|1|prm/twisting_column_ale.prm|"
  "box_fv|1|prm/box.prm|C - Discretisation/Method=fv"
  "patch_fv|1|prm/translation_patch.prm|C - Discretisation/Method=fv"
  "twisting_fv|1|prm/twisting_column.prm|C - Discretisation/Method=fv"
  "twisting_ale_fv|1|prm/twisting_column_ale.prm|C - Discretisation/Method=fv"
  "twisting_fv_np2|2|prm/twisting_column.prm|C - Discretisation/Method=fv;A - Scene/Resolution=M2"
  "taylor_bar_ale|1|prm/taylor_bar_ale.prm|D - Time/End time=2e-5"
  "taylor_bar_ale_np2|2|prm/taylor_bar_ale.prm|A - Scene/Resolution=M1;D - Time/End time=2e-5"
  "taylor_bar_ale_fv|1|prm/taylor_bar_ale.prm|C - Discretisation/Method=fv;A - Scene/Resolution=M1;D - Time/End time=2e-5"
  "coining|1|prm/coining.prm|D - Time/End time=2e-5"
  "stretching_bar|1|prm/stretching_bar.prm|"
)

run_case() { # binary outdir ranks prm sets
  local bin=$1 out=$2 ranks=$3 prm=$4 sets=$5
  local args=("$prm" --set "G - Output/Directory=$out" --set "G - Output/Write VTU=false")
  [ -n "$quick" ] && args+=(--set "D - Time/Maximum steps=60")
  if [ -n "$sets" ]; then
    IFS=';' read -ra extra <<<"$sets"
    for s in "${extra[@]}"; do args+=(--set "$s"); done
  fi
  local rc=0
  mpirun -np "$ranks" "$bin" "${args[@]}" >"$out.log" 2>&1 || rc=$?
  echo "$rc" >"$out.rc"
  if [ "$rc" != 0 ] && [ "$rc" != 3 ]; then
    echo "run failed (exit $rc): $bin $prm ($out.log)" >&2
    tail -5 "$out.log" >&2
    return 1
  fi
}

status=0
printf "%-20s %6s %6s %12s  %s\n" case rows_old rows_new max_rel_diff column
# (rows: monitor rows of each run; column: where the largest difference is)
for c in "${cases[@]}"; do
  IFS='|' read -r name ranks prm sets pscale <<<"$c"
  run_case "$old" "$work/$name.old" "$ranks" "$prm" "$sets" || { status=1; continue; }
  run_case "$new" "$work/$name.new" "$ranks" "$prm" "$sets" || { status=1; continue; }
  if ! cmp -s "$work/$name.old.rc" "$work/$name.new.rc"; then
    echo "$name: exit codes differ ($(cat "$work/$name.old.rc") vs $(cat "$work/$name.new.rc"))"
    status=1
    continue
  fi
  python3 - "$work/$name.old/monitors.csv" "$work/$name.new/monitors.csv" \
    "$name" "$tol" "${pscale:-0}" <<'EOF' || status=1
import csv, math, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
name, tol, pscale = sys.argv[3], float(sys.argv[4]), float(sys.argv[5])
worst, where = 0.0, "-"
if len(a) != len(b):
    print(f"{name:20s} {len(a):6d} {len(b):6d} {'DIFFERENT':>12s}  rows")
    sys.exit(1)
# columns one build writes and the other does not are named, not compared
only = [("-" + c.strip()) for c in a[0].keys() if c not in b[0].keys()] + [
    ("+" + c.strip()) for c in b[0].keys() if c not in a[0].keys()]
def colmax(c):
    v = [abs(float(r[c])) for r in a]
    v = [u for u in v if not math.isnan(u)]
    return max(v) if v else 0.0
for col in [c for c in a[0].keys() if c in b[0].keys()]:
    x = [float(r[col]) for r in a]
    y = [float(r[col]) for r in b]
    if all(math.isnan(u) and math.isnan(v) for u, v in zip(x, y)):
        continue
    scale = max(colmax(col), 1e-300)
    if col[-2:] in ("_x", "_y", "_z"):
        scale = max(scale, *(colmax(col[:-1] + k) for k in "xyz"))
    if col.strip().startswith("linear_momentum_"):
        scale = max(scale, pscale)
    d = max((abs(u - v) if not (math.isnan(u) and math.isnan(v)) else 0.0)
            for u, v in zip(x, y)) / scale
    if not d <= worst and not math.isnan(worst):
        worst, where = d, col
    if math.isnan(d):
        worst, where = float("nan"), col
print(f"{name:20s} {len(a):6d} {len(b):6d} {worst:12.3e}  {where}"
      + (f"  (columns {' '.join(only)})" if only else ""))
sys.exit(0 if worst <= tol else 1)
EOF
done
rm -rf "$work"
exit $status
