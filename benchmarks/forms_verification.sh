#!/usr/bin/env bash
# The forms of paper §4 (doc/forms.md), verification runs beside the tests:
# - the manufactured solution (§11.2, dummy particles, Mie-Gruneisen, to
#   1e-3 s) on 9^3, 17^3, 33^3 particles with the updated reference form
#   (F_bar_Psi = I), the velocity-shifting form (Fickian law, default A) and
#   total Lagrangian: the relative L2 errors of v, P, theta and their
#   observed orders;
# - the rotating column (§11.3, M1, to 0.05 s): the drift of the linear and
#   angular momenta, total Lagrangian and updated reference with the
#   projection (75)-(78), velocity shifting without it (refused there).
# The Eulerian form (22) runs the manufactured solution with the
# inflow/outflow state on the dummy band (ours: the exact state of the
# material at x and t), and the translation patch (§11.1) as a fixed window
# of the translating body (M1, to 0.5 s: the largest errors over the
# steps), and the manufactured solution at U0 = 0.02 m to 5e-3 s (ours,
# with total Lagrangian), where the material moves through its particles;
# it refuses the rotating column (free surfaces): doc/forms.md.
#
#   benchmarks/forms_verification.sh [BUILD]      (default build/)
#
# Writes doc/results/forms_verification.txt and the chart
# doc/results/forms_precision.png (scripts/plot_forms_precision.py).
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}
W=/tmp/alesph-forms-verification
OUT=doc/results/forms_verification.txt
mkdir -p $W doc/results
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# the prm file's ALE motion is refused by the forms that take W from
# themselves: drop it
sed '/^subsection I - ALE motion/,/^end/d' prm/manufactured.prm > $W/manufactured.prm
# the relative L2 errors at the end of a manufactured run and the orders
# against the previous size
cat > $W/errors.py <<'PY'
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
sed '/^subsection I - ALE motion/,/^end/d' prm/translation_patch.prm > $W/translation_patch.prm
{
  echo "# benchmarks/forms_verification.sh, $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git rev-parse --short HEAD)"
  echo "# translation patch (M1, Mie-Gruneisen, v0 = (3, 4, 0) m/s, to 0.5 s): largest relative L2 errors over the steps"
  for f in ale eulerian; do
    d=$W/patch_$f
    # (the ALE run keeps the prm file's motion, the Eulerian one reads none)
    p=$W/translation_patch.prm
    [ $f = ale ] && p=prm/translation_patch.prm
    $B/alesph $p --set "C - Discretisation/Formulation=$f" \
      --set "D - Time/End time=0.5" \
      --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" \
      > $d.log 2>&1
    /usr/bin/python3 - "$d/monitors.csv" "$f" <<'PY'
import csv, sys
path, f = sys.argv[1:]
rows = list(csv.DictReader(open(path), skipinitialspace=True))
e = [max(float(r[k]) for r in rows) for k in ("l2_error_velocity", "l2_error_stress", "l2_error_temperature")]
print(f"{f} steps {rows[-1]['step']} t {float(rows[-1]['time']):.4g} max errors v {e[0]:.3e} P {e[1]:.3e} theta {e[2]:.3e}")
PY
  done
  echo "# manufactured solution (dummy particles, to 1e-3 s): relative L2 errors at the end and orders"
  for f in total_lagrangian updated_reference velocity_shifting eulerian; do
    prev=""
    for n in 9 17 33; do
      d=$W/mms_${f}_$n
      $B/alesph $W/manufactured.prm --set "C - Discretisation/Formulation=$f" \
        --set "E - Box/Particles per direction=$n,$n,$n" \
        --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" \
        > $d.log 2>&1
      line=$(/usr/bin/python3 $W/errors.py "$d/monitors.csv" "$n" "$prev")
      echo "$f ${line%%|*}"
      prev=${line##*|}
    done
  done
  echo "# manufactured solution with U0 = 0.02 m (A - Scene/Manufactured amplitude, ours), to 5e-3 s: the material moves up to 0.028 m through the Eulerian particles"
  for f in total_lagrangian eulerian; do
    prev=""
    for n in 9 17 33; do
      d=$W/mms_big_${f}_$n
      $B/alesph $W/manufactured.prm --set "C - Discretisation/Formulation=$f" \
        --set "A - Scene/Manufactured amplitude=0.02" --set "D - Time/End time=5e-3" \
        --set "E - Box/Particles per direction=$n,$n,$n" \
        --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" \
        > $d.log 2>&1
      line=$(/usr/bin/python3 $W/errors.py "$d/monitors.csv" "$n" "$prev")
      echo "$f U0=0.02 ${line%%|*}"
      prev=${line##*|}
    done
  done
  echo "# rotating column M1 to 0.05 s: momentum drifts (linear relative to sum |p|, angular relative to |L(0)|)"
  for f in total_lagrangian updated_reference velocity_shifting; do
    d=$W/rot_$f
    proj=true
    [ $f = velocity_shifting ] && proj=false
    $B/alesph prm/rotating_column.prm --set "C - Discretisation/Formulation=$f" \
      --set "D - Time/End time=0.05" \
      --set "D - Time/Angular momentum projection=$proj" \
      --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" \
      > $d.log 2>&1 || true
    /usr/bin/python3 - "$d/monitors.csv" "$f" "$proj" <<'PY'
import csv, sys
path, f, proj = sys.argv[1:]
rows = list(csv.DictReader(open(path), skipinitialspace=True))
L0 = [float(rows[0][f"angular_momentum_{c}"]) for c in "xyz"]
n0 = max(abs(x) for x in L0)
dl = max(abs(float(r[f"linear_momentum_{c}"]) - float(rows[0][f"linear_momentum_{c}"])) for r in rows for c in "xyz")
dL = max(abs(float(r[f"angular_momentum_{c}"]) - L0[i]) for r in rows for i, c in enumerate("xyz")) / n0
E0, E1 = float(rows[0]["total_energy"]), float(rows[-1]["total_energy"])
print(f"{f} projection {proj} steps {rows[-1]['step']} t {float(rows[-1]['time']):.4g} "
      f"max |dP_lin| {dl:.3e} kg m/s, max |dL|/|L0| {dL:.3e}, E(end)/E(0) {E1 / E0:.6f}")
PY
  done
  # the Eulerian form refuses it (free surfaces): its message
  echo "eulerian: $($B/alesph prm/rotating_column.prm --set "C - Discretisation/Formulation=eulerian" \
    --set "D - Time/Angular momentum projection=false" \
    --set "G - Output/Directory=$W/rot_eulerian" 2>&1 | grep -o 'Error.*' | cut -c1-160) ..."
} | tee $OUT
/usr/bin/python3 scripts/plot_forms_precision.py $OUT doc/results/forms_precision.png
