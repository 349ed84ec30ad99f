#!/usr/bin/env bash
# Work-precision charts (issue 9): error against wall time and against the
# number of nodes, per method, on 1 and 2 ranks.
#
#   benchmarks/work_precision.sh                 (both studies)
#   benchmarks/work_precision.sh manufactured | twisting
#   SIZES="9 17 33 49" RESOLUTIONS="M1 M2 M3 M4" RANKS="1 2" METHODS="..."
#
# - manufactured (§11.2, prm/manufactured.prm, Mie-Gruneisen, exact
#   Dirichlet data on the dummy particles, t = 1e-3 s): the relative L2
#   errors of v, P and theta against the exact solution, on N^3 nodes;
# - twisting (§11.4, prm/twisting_column.prm, to 0.1 s): the relative L2
#   error over time of the twist history at probe A against the finest FV
#   run (total Lagrangian FV at M5 = 17 x 97 x 17 nodes, 1 rank), at
#   M1-M4.
# Methods: tl_sph, ale_sph (the sinusoidal motion (79) of the prm files),
# ctlf (classical TL SPH, formulation $CTLF_FORMULATION), tl_fv, ale_fv,
# and the forms of §4 (doc/forms.md; manufactured study only, on the total
# Lagrangian prm file): vs_sph (velocity shifting (19), the Fickian law),
# ur_sph (updated reference (20), F_bar_Psi = I), ur_update_sph (the same
# with a reference update every 2 steps, ours), eul_sph (Eulerian (22),
# the inflow/outflow state on the dummy band, ours). NAME (default
# work_precision) names the CSV and the chart. A
# method that refuses a scene (exit code 2) or that the guard stops (exit
# code 3) is recorded as such, with no error. Wall time is the whole
# process (set-up included), measured on this machine: run it idle.
# Writes doc/results/work_precision.csv (the first line says date, machine,
# commit and command) and doc/results/work_precision.png.
set -uo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
OUT=doc/results
W=/tmp/alesph-work-precision
mkdir -p "$OUT" $W
studies=${*:-"manufactured twisting"}
sizes=${SIZES:-"9 17 33 49"}
resolutions=${RESOLUTIONS:-"M1 M2 M3 M4"}
ranks=${RANKS:-"1 2"}
methods=${METHODS:-"tl_sph ale_sph ctlf tl_fv ale_fv"}
CTLF_FORMULATION=${CTLF_FORMULATION:-classical_total_lagrangian}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
NAME=${NAME:-work_precision}
csv=$OUT/$NAME.csv
{
  echo "# $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), commit $(git rev-parse --short HEAD), command: SIZES=\"$sizes\" RESOLUTIONS=\"$resolutions\" RANKS=\"$ranks\" METHODS=\"$methods\" benchmarks/work_precision.sh $studies"
  echo "study,method,ranks,resolution,nodes,steps,wall_s,outcome,error_velocity,error_stress,error_temperature,error_twist_A"
} >$csv

# the manufactured prm without its ALE motion, for total Lagrangian runs
sed '/^subsection I - ALE motion/,/^end/d' prm/manufactured.prm >$W/manufactured_tl.prm

sets_of() { # study method -> prm and --set assignments, ';'-separated
  local study=$1 m=$2 prm
  if [ $study = manufactured ]; then
    case $m in
      tl_* | ctlf | vs_* | ur_* | eul_*) prm=$W/manufactured_tl.prm ;;
      *) prm=prm/manufactured.prm ;;
    esac
  else
    case $m in
      tl_* | ctlf) prm=prm/twisting_column.prm ;;
      *) prm=prm/twisting_column_ale.prm ;;
    esac
  fi
  local s="$prm"
  case $m in
    tl_sph) s+=";C - Discretisation/Formulation=total_lagrangian;C - Discretisation/Method=sph" ;;
    ale_sph) s+=";C - Discretisation/Formulation=ale;C - Discretisation/Method=sph" ;;
    ctlf) s+=";C - Discretisation/Formulation=$CTLF_FORMULATION;C - Discretisation/Method=sph" ;;
    tl_fv) s+=";C - Discretisation/Formulation=total_lagrangian;C - Discretisation/Method=fv" ;;
    ale_fv) s+=";C - Discretisation/Formulation=ale;C - Discretisation/Method=fv" ;;
    vs_sph) s+=";C - Discretisation/Formulation=velocity_shifting" ;;
    ur_sph) s+=";C - Discretisation/Formulation=updated_reference" ;;
    ur_update_sph) s+=";C - Discretisation/Formulation=updated_reference;C - Discretisation/Reference update interval=2" ;;
    eul_sph) s+=";C - Discretisation/Formulation=eulerian" ;;
  esac
  echo "$s"
}

run() { # study method ranks resolution-assignment label dir
  local study=$1 m=$2 np=$3 res=$4 label=$5 d=$6
  local IFS=';'
  read -ra parts <<<"$(sets_of $study $m)"
  unset IFS
  local args=("${parts[0]}" --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" --set "$res")
  for s in "${parts[@]:1}"; do args+=(--set "$s"); done
  local start end rc=0
  start=$(date +%s.%N)
  mpirun -np $np "$B/alesph" "${args[@]}" >"$d.log" 2>&1 || rc=$?
  end=$(date +%s.%N)
  echo "$rc $(echo "$end - $start" | bc)" >"$d.rc"
}

row() { # study method ranks label dir reference-dir
  /usr/bin/python3 - "$@" >>$csv <<'PY'
import csv, re, sys
study, m, np, label, d, ref = sys.argv[1:]
rc, wall = open(d + ".rc").read().split()
log = open(d + ".log").read()
nodes = re.search(r"(\d+) particles on", log)
nodes = nodes.group(1) if nodes else ""
outcome = {"0": "completed", "2": "refused", "3": "failed"}.get(rc, "crashed")
ev = es = et = ea = steps = ""
if rc == "0":
    rows = list(csv.DictReader(open(d + "/monitors.csv"), skipinitialspace=True))
    last = rows[-1]
    steps = last["step"]
    if study == "manufactured":
        ev, es, et = (last["l2_error_velocity"], last["l2_error_stress"],
                      last["l2_error_temperature"])
    else:
        R = list(csv.DictReader(open(ref + "/monitors.csv"), skipinitialspace=True))
        tr = [float(r["time"]) for r in R]
        yr = [float(r["probe_A_twist"]) for r in R]
        def at(t):
            import bisect
            j = min(max(bisect.bisect_left(tr, t), 1), len(tr) - 1)
            w = (t - tr[j - 1]) / (tr[j] - tr[j - 1])
            return (1 - w) * yr[j - 1] + w * yr[j]
        num = den = 0.0
        for a, b in zip(rows[:-1], rows[1:]):
            # trapezoid in time of (twist - reference)^2 and reference^2
            ta, tb = float(a["time"]), float(b["time"])
            da = float(a["probe_A_twist"]) - at(ta)
            db = float(b["probe_A_twist"]) - at(tb)
            num += 0.5 * (tb - ta) * (da * da + db * db)
            den += 0.5 * (tb - ta) * (at(ta) ** 2 + at(tb) ** 2)
        ea = f"{(num / den) ** 0.5:.6e}"
print(f"{study},{m},{np},{label},{nodes},{steps},{float(wall):.3f},{outcome},{ev},{es},{et},{ea}")
PY
  tail -1 $csv >&2
}

for study in $studies; do
  ref=$W/twisting_reference_fv_M5
  if [ $study = twisting ] && [ ! -f $ref/monitors.csv ]; then
    run twisting tl_fv 1 "A - Scene/Resolution=M5" M5 $ref
  fi
  for np in $ranks; do
    for m in $methods; do
      if [ $study = manufactured ]; then
        for n in $sizes; do
          d=$W/${study}_${m}_np${np}_$n
          run $study $m $np "E - Box/Particles per direction=$n,$n,$n" $n $d
          row $study $m $np $n $d $ref
        done
      else
        for r in $resolutions; do
          d=$W/${study}_${m}_np${np}_$r
          run $study $m $np "A - Scene/Resolution=$r" $r $d
          row $study $m $np $r $d $ref
        done
      fi
    done
  done
done
/usr/bin/python3 scripts/plot_work_precision.py $csv $OUT/$NAME.png
