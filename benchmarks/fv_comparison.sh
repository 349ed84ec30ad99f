#!/usr/bin/env bash
# SPH against the vertex-centred FV on the same scene (issue 9, doc/fv.md):
# the twisting column (§11.4) at M1-M3, total Lagrangian (prm/twisting_column.prm)
# and with the prescribed ALE motion (prm/twisting_column_ale.prm), each with
# C - Discretisation/Method = sph and fv, everything else as in the prm file.
#   benchmarks/fv_comparison.sh [M1 M2 M3]
# Writes doc/results/fv_twisting.csv (twist at both probes at t = 0.1 s,
# accumulated dissipation, steps, wall time per run), the largest difference
# SPH - FV of the twist histories at each resolution, and the charts
# doc/results/fv_twisting_{tl,ale}_twist.png (scripts/plot_monitors.py).
set -euo pipefail
cd "$(dirname "$0")/.."
B=build
OUT=doc/results
W=/tmp/alesph-bench/fv_comparison
mkdir -p "$OUT" "$W"
resolutions=${*:-"M1 M2 M3"}
CSV=$OUT/fv_twisting.csv
echo "formulation,method,resolution,twist_A,twist_B,dissipated_fraction,steps,wall_s" > $CSV
for form in tl ale; do
  prm=prm/twisting_column.prm
  [ $form = ale ] && prm=prm/twisting_column_ale.prm
  files=() labels=()
  for r in $resolutions; do
    for m in sph fv; do
      d=$W/${form}_${m}_$r
      start=$(date +%s.%N)
      $B/alesph $prm --set "C - Discretisation/Method=$m" \
        --set "A - Scene/Resolution=$r" --set "G - Output/Directory=$d" \
        --set "G - Output/Write VTU=false" > $d.log 2>&1
      end=$(date +%s.%N)
      /usr/bin/python3 - "$form" "$m" "$r" "$d/monitors.csv" "$start" "$end" >> $CSV <<'PY'
import csv, sys
form, m, r, path, t0, t1 = sys.argv[1:]
rows = list(csv.DictReader(open(path), skipinitialspace=True))
a, b = rows[0], rows[-1]
print(f"{form},{m},{r},{b['probe_A_twist']},{b['probe_B_twist']},"
      f"{float(b['accumulated_numerical_dissipation']) / float(a['total_energy']):.4f},"
      f"{b['step']},{float(t1) - float(t0):.2f}")
PY
      tail -1 $CSV
      files+=("$d/monitors.csv") labels+=("$m $r")
    done
    # largest |twist_SPH(t) - twist_FV(t)| at probe A over the run, the FV
    # history interpolated at the SPH output times
    /usr/bin/python3 - "$W/${form}_sph_$r/monitors.csv" "$W/${form}_fv_$r/monitors.csv" "$form $r" <<'PY'
import csv, sys
def read(p):
    rows = list(csv.DictReader(open(p), skipinitialspace=True))
    return [float(r["time"]) for r in rows], [float(r["probe_A_twist"]) for r in rows]
ts, ws = read(sys.argv[1])
tf, wf = read(sys.argv[2])
def at(t):
    for k in range(1, len(tf)):
        if tf[k] >= t:
            s = (t - tf[k - 1]) / (tf[k] - tf[k - 1])
            return wf[k - 1] + s * (wf[k] - wf[k - 1])
    return wf[-1]
d = max(abs(w - at(t)) for t, w in zip(ts, ws))
print(f"{sys.argv[3]}: largest |twist_A SPH - FV| over the run {d:.3f} rad")
PY
  done
  /usr/bin/python3 scripts/plot_monitors.py "${files[@]}" \
    --labels "$(IFS=,; echo "${labels[*]}")" --output $OUT/fv_twisting_$form \
    --title "Twisting column, $form: SPH and FV" > /dev/null
  # keep only the twist chart
  rm -f $OUT/fv_twisting_${form}_{energy,dissipation,momentum,probes}.png
done
