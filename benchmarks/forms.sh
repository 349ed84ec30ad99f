#!/usr/bin/env bash
# The velocity-shifting form (19) on the Taylor bar (issue 23, doc/forms.md):
# total Lagrangian, the solved ALE motion (prm/taylor_bar_ale.prm) and the
# velocity-shifting form with the Fickian law, at M1 to 80 us, for the
# impact velocities 227, 300 and 400 m/s. Writes doc/results/forms_*.csv
# (thinned monitors), doc/results/forms_taylor_bar.csv (one line per run:
# outcome, steps, foot radius, length, particle regularity, balance, the
# largest shifting speed and the J_Psi range) and
# doc/results/forms_taylor_bar.png (scripts/plot_forms.py).
#
#   benchmarks/forms.sh                   (B=build RES=M1 by default)
set -uo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
RES=${RES:-M1}
OUT=doc/results
W=/tmp/alesph-forms
mkdir -p $OUT $W
VS="C - Discretisation/Formulation=velocity_shifting"
run() { # name prm sets...
  local name=$1 prm=$2
  shift 2
  local args=(prm/$prm --set "A - Scene/Resolution=$RES" --set "G - Output/Write VTU=false"
    --set "G - Output/Directory=$W/$name")
  for s in "$@"; do args+=(--set "$s"); done
  local rc=0
  "$B/alesph" "${args[@]}" >$W/$name.log 2>&1 || rc=$?
  echo "$name $rc" >>$W/outcomes
}
rm -f $W/outcomes
for V in 227 300 400; do
  IV="A - Scene/Impact velocity=$V"
  run tl_$V taylor_bar.prm "$IV"
  run ale_$V taylor_bar_ale.prm "$IV"
  run vs_local_0.01_$V taylor_bar.prm "$IV" "$VS"
  run vs_local_0.1_$V taylor_bar.prm "$IV" "$VS" "C - Discretisation/Shifting coefficient=0.1"
  if [ $V = 227 ]; then
    run vs_local_1_$V taylor_bar.prm "$IV" "$VS" "C - Discretisation/Shifting coefficient=1"
    for A in 0.01 0.03 0.1; do
      run vs_maximum_${A}_$V taylor_bar.prm "$IV" "$VS" "C - Discretisation/Shifting coefficient=$A" \
        "C - Discretisation/Shifting velocity scale=maximum"
    done
  fi
done
for d in $W/*/; do
  n=$(basename $d)
  [ -f $d/monitors.csv ] && /usr/bin/python3 scripts/thin_monitors.py $d/monitors.csv $OUT/forms_$n.csv 100
done
/usr/bin/python3 scripts/plot_forms.py $W $OUT "$(date -u +%Y-%m-%d), $(nproc) cores, commit $(git rev-parse --short HEAD), RES=$RES"
