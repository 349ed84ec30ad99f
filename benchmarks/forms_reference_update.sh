#!/usr/bin/env bash
# The updated reference form (20) with the reference update (ours, issue
# 23, doc/forms.md "The reference update"): the Taylor bar (§11.5, M1 to
# 80 us, copper of prm/taylor_bar.prm) at 227, 300 and 400 m/s, total
# Lagrangian, the solved ALE motion (prm/taylor_bar_ale.prm) and the
# updated reference form without and with the update (every N steps, or
# when the stretch of F_Phi passes S); and the manufactured solution
# (U0 = 0.02 m, to 5e-3 s, 9^3-33^3) with and without an update every 2
# steps. Writes doc/results/forms_reference_update.txt.
#
#   benchmarks/forms_reference_update.sh        (B=build RES=M1 by default)
set -uo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
RES=${RES:-M1}
W=/tmp/alesph-forms-ru
OUT=doc/results/forms_reference_update.txt
mkdir -p $W doc/results
UR="C - Discretisation/Formulation=updated_reference"
run() { # name prm sets...
  local name=$1 prm=$2
  shift 2
  local args=(prm/$prm --set "A - Scene/Resolution=$RES" --set "G - Output/Write VTU=false"
    --set "G - Output/Directory=$W/$name")
  for s in "$@"; do args+=(--set "$s"); done
  local rc=0
  nice "$B/alesph" "${args[@]}" >$W/$name.log 2>&1 || rc=$?
  echo "$name $rc" >>$W/outcomes
}
rm -f $W/outcomes
for V in 227 300 400; do
  IV="A - Scene/Impact velocity=$V"
  run tl_$V taylor_bar.prm "$IV"
  run ale_$V taylor_bar_ale.prm "$IV"
  run ur_$V taylor_bar.prm "$IV" "$UR"
  for N in 20 100 500; do
    run ur_interval_${N}_$V taylor_bar.prm "$IV" "$UR" "C - Discretisation/Reference update interval=$N"
  done
  for S in 0.2 0.5; do
    run ur_stretch_${S}_$V taylor_bar.prm "$IV" "$UR" "C - Discretisation/Reference update stretch=$S"
  done
done
{
  echo "# benchmarks/forms_reference_update.sh, $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git rev-parse --short HEAD), RES=$RES"
  echo "# Taylor bar to 80 us: outcome, end time, steps, reference updates, foot radius and length (probes), smallest neighbour distance ratio to the last reference (min over the run) and to the lattice (at the end), balance / E(0)"
  /usr/bin/python3 - $W <<'PY'
import csv, re, sys
from pathlib import Path
w = Path(sys.argv[1])
for line in (w / "outcomes").read_text().splitlines():
    name, rc = line.split()
    R = [{k: float(v) for k, v in r.items() if v not in (None, "")}
         for r in csv.DictReader(open(w / name / "monitors.csv"), skipinitialspace=True)]
    x = R[-1]
    E0 = R[0]["total_energy"] - R[0]["external_work"]
    if rc == "0":
        outcome = "completed"
    else:
        m = re.search(r"cause: ([^)]+)\)", (w / (name + ".log")).read_text())
        outcome = "stopped (" + (m.group(1) if m else "exit " + rc) + ")"
    ratio = min(r["min_neighbour_distance_ratio"] for r in R[1:]) if len(R) > 1 else 1
    lat = x.get("min_lattice_distance_ratio", x["min_neighbour_distance_ratio"])
    print(f"{name:22s} {outcome:22s} t {x['time']*1e6:6.2f} us steps {int(x['step']):6d} "
          f"updates {int(x.get('reference_updates', 0)):4d} foot {(3.2e-3 + x['probe_foot_ux'])*1e3:.3f} mm "
          f"length {(32.4e-3 + x['probe_top_uz'])*1e3:.3f} mm ratio {ratio:.4f} lattice ratio {lat:.4f} "
          f"balance {x['energy_balance']/E0:.2e}")
PY
  echo "# manufactured solution, U0 = 0.02 m, to 5e-3 s: relative L2 errors at the end and orders"
  sed '/^subsection I - ALE motion/,/^end/d' prm/manufactured.prm > $W/manufactured.prm
  for N in 0 2; do
    prev=""
    for n in 9 17 33; do
      d=$W/mms_${N}_$n
      nice $B/alesph $W/manufactured.prm --set "$UR" \
        --set "C - Discretisation/Reference update interval=$N" \
        --set "A - Scene/Manufactured amplitude=0.02" --set "D - Time/End time=5e-3" \
        --set "E - Box/Particles per direction=$n,$n,$n" \
        --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" > $d.log 2>&1
      line=$(/usr/bin/python3 - "$d/monitors.csv" "$n" "$prev" <<'PY'
import csv, math, sys
path, n, prev = sys.argv[1], int(sys.argv[2]), sys.argv[3]
r = list(csv.DictReader(open(path), skipinitialspace=True))[-1]
e = [float(r[k]) for k in ("l2_error_velocity", "l2_error_stress", "l2_error_temperature")]
out = f"{n} steps {r['step']} errors v {e[0]:.4e} P {e[1]:.4e} theta {e[2]:.4e}"
if prev:
    pn, *pe = prev.split(",")
    h0, h1 = 1 / (int(pn) - 1), 1 / (n - 1)
    o = [math.log(float(a) / b) / math.log(h0 / h1) for a, b in zip(pe, e)]
    out += f" orders {o[0]:.2f} {o[1]:.2f} {o[2]:.2f}"
print(out + "|" + f"{n}," + ",".join(repr(x) for x in e))
PY
)
      echo "update interval $N: $(grep -c 'reference update ' $d.log) updates, ${line%%|*}"
      prev=${line##*|}
    done
  done
} > $OUT
cat $OUT
