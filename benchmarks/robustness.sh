#!/usr/bin/env bash
# Robustness map (issue 9): sweeps the parameters that break methods, for
# each method on each scene it suits, and records whether each run
# completed, was stopped by the instability guard (exit code 3: time, step
# and cause from its message) or was refused (exit code 2: the method does
# not support the scene).
#
#   benchmarks/robustness.sh [twisting] [taylor]     (default: both)
#   B=build RES=M1 METHODS="tl_sph ale_sph" benchmarks/robustness.sh
#   CSV=doc/results/robustness_taylor.csv benchmarks/robustness.sh taylor
#
# Methods: tl_sph (Godunov total Lagrangian SPH), ale_sph (ALE SPH: the
# sinusoidal motion (79) on the twisting column, the solved motion on the
# Taylor bar), ctlf (classical displacement-based TL SPH, formulation
# $CTLF_FORMULATION), ale_fv (ALE vertex-centred FV, C - Discretisation/
# Method = fv), and the forms of §4 (doc/forms.md): vs_sph (velocity
# shifting (19), the Fickian law at its default), ur_sph (updated reference
# (20), F_bar_Psi = I), ru_sph (the same with the reference update, ours:
# Reference update stretch = 0.2), eu_sph (Eulerian (22), which refuses both
# scenes: free surfaces), and tl_sph_multirate / ale_sph_multirate (tl_sph
# and ale_sph with D - Time/Time stepping = multirate, ours,
# doc/multirate.md). Sweeps, each about the scene's prm file:
#   twisting column (prm/twisting_column.prm, RES, to 0.1 s): CFL 0.3-1.5,
#     Omega_0 105-400 rad/s, resolution M1-M3, beta of (79) 0-0.1 m (ALE);
#   Taylor bar (prm/taylor_bar.prm / taylor_bar_ale.prm, RES, to 80 us):
#     CFL 0.3-1.5, impact velocity 100-400 m/s.
# Writes doc/results/robustness.csv (one line per run; the first line says
# date, machine and command) and doc/results/robustness.png
# (scripts/plot_robustness.py). The wall times in the CSV are those of a
# shared machine, not timings.
set -uo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
RES=${RES:-M1}
CTLF_FORMULATION=${CTLF_FORMULATION:-classical_total_lagrangian}
OUT=doc/results
W=/tmp/alesph-robustness
mkdir -p "$OUT" $W
scenes=${*:-"twisting taylor"}
methods=${METHODS:-"tl_sph ale_sph ctlf ale_fv"}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# CSV=FILE writes the runs there instead (e.g. one sweep per file); the
# chart is drawn from every doc/results/robustness*.csv
csv=${CSV:-$OUT/robustness.csv}
{
  echo "# $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), commit $(git rev-parse --short HEAD), command: RES=$RES METHODS=\"$methods\" benchmarks/robustness.sh $scenes"
  echo "scene,method,parameter,value,outcome,time_s,step,cause,wall_s"
} >$csv

# method -> the --set assignments of that method on a scene
method_sets() { # scene method
  case "$2" in
    tl_sph) echo "C - Discretisation/Formulation=total_lagrangian;I - ALE motion/Motion=none" ;;
    ale_sph)
      if [ "$1" = twisting ]; then
        echo "C - Discretisation/Formulation=ale;I - ALE motion/Motion=sinusoidal;I - ALE motion/Amplitude=0.02;I - ALE motion/Period=0.1"
      else
        echo "" # prm/taylor_bar_ale.prm: the solved motion
      fi ;;
    ctlf) echo "C - Discretisation/Formulation=$CTLF_FORMULATION;I - ALE motion/Motion=none" ;;
    # the forms of §4 (doc/forms.md): none reads an ALE motion
    vs_sph) echo "C - Discretisation/Formulation=velocity_shifting;I - ALE motion/Motion=none" ;;
    ur_sph) echo "C - Discretisation/Formulation=updated_reference;I - ALE motion/Motion=none" ;;
    # (ours, doc/forms.md: with the reference update when the stretch of
    # F_Phi passes 0.2)
    ru_sph) echo "C - Discretisation/Formulation=updated_reference;C - Discretisation/Reference update stretch=0.2;I - ALE motion/Motion=none" ;;
    eu_sph) echo "C - Discretisation/Formulation=eulerian;I - ALE motion/Motion=none" ;;
    # (ours, doc/multirate.md: the same methods with the levels)
    tl_sph_multirate | ale_sph_multirate)
      echo "$(method_sets "$1" "${2%_multirate}");D - Time/Time stepping=multirate" ;;
    ale_fv)
      if [ "$1" = twisting ]; then
        echo "C - Discretisation/Method=fv;C - Discretisation/Formulation=ale;I - ALE motion/Motion=sinusoidal;I - ALE motion/Amplitude=0.02;I - ALE motion/Period=0.1"
      else
        echo "C - Discretisation/Method=fv"
      fi ;;
  esac
}

run() { # scene method parameter value prm sets...
  local scene=$1 method=$2 par=$3 val=$4 prm=$5
  shift 5
  local d=$W/${scene}_${method}_${par// /_}_$val
  local args=("$prm" --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false"
    --set "A - Scene/Resolution=$RES")
  local IFS=';'
  for s in $(method_sets "$scene" "$method") "$@"; do
    [ -n "$s" ] && args+=(--set "$s")
  done
  unset IFS
  local start end rc=0
  start=$(date +%s.%N)
  timeout 1800 "$B/alesph" "${args[@]}" >"$d.log" 2>&1 || rc=$?
  end=$(date +%s.%N)
  local outcome time step cause
  case $rc in
    0) outcome=completed
       time=$(tail -1 "$d/monitors.csv" | cut -d, -f1 | xargs)
       step="" cause="" ;;
    3) outcome=failed
       read -r time step cause < <(/usr/bin/python3 - "$d.log" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"Instability at t = (\S+) s, step (\d+)(?: \(cause: ([^)]*)\))?: (.*)", text)
if not m:
    print("nan 0 unknown")
    sys.exit()
if m.group(3):
    print(m.group(1), m.group(2), m.group(3).replace(" <= ", "<=").replace(" ", "_").replace(",", ";"))
    sys.exit()
c = m.group(4)
cause = ("clumping" if "particle clumping" in c else
         "dt_collapse" if "time step (70) fell" in c else
         "energy_growth" if "total energy" in c else
         "J<=0" if "(inverted particle)" in c else
         "J_Psi<=0" if "inverted the material map" in c else
         "NaN" if "not a number" in c else
         c.split(":")[0].replace(",", ";")[:40])
print(m.group(1), m.group(2), cause)
PY
)
       ;;
    2) outcome=refused time="" step=""
       cause=$(grep -m1 -o "allowed[^.]*" "$d.log" | tr ',' ';' | head -c 60) ;;
    *) outcome=crashed time="" step="" cause="exit $rc" ;;
  esac
  echo "$scene,$method,$par,$val,$outcome,$time,$step,$cause,$(echo "$end - $start" | bc)" | tee -a $csv >&2
}

for scene in $scenes; do
  if [ "$scene" = twisting ]; then
    prm=prm/twisting_column.prm
    for m in $methods; do
      for c in ${CFLS:-0.3 0.6 0.9 1.2 1.5}; do run twisting $m CFL $c $prm "D - Time/CFL=$c"; done
      for o in 105 200 300 400; do run twisting $m Omega_0 $o $prm "A - Scene/Angular velocity=$o"; done
      for r in M1 M2 M3; do
        run twisting $m resolution $r $prm "A - Scene/Resolution=$r"
      done
    done
    for b in 0 0.02 0.05 0.1; do
      for m in $methods; do
        case $m in ale_sph | ale_fv | ale_sph_multirate) run twisting $m beta $b $prm "I - ALE motion/Amplitude=$b" ;; esac
      done
    done
  else
    for m in $methods; do
      prm=prm/taylor_bar.prm
      # the ALE methods run the solved motion of prm/taylor_bar_ale.prm
      case $m in ale_sph | ale_fv | ale_sph_multirate) prm=prm/taylor_bar_ale.prm ;; esac
      for c in 0.3 0.9 1.2 1.5; do run taylor $m CFL $c $prm "D - Time/CFL=$c"; done
      for v in 100 200 300 400; do run taylor $m velocity $v $prm "A - Scene/Impact velocity=$v"; done
    done
  fi
done
/usr/bin/python3 scripts/plot_robustness.py $OUT/robustness*.csv $OUT/robustness.png
