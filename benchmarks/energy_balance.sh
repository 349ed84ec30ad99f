#!/usr/bin/env bash
# The energy balance of driven runs (doc/ale_plasticity.md, "The balance in
# every run"): a box pushed by a velocity face (prm/box.prm at rest, face
# y+ at 0; -5 min(t/0.002, 1); 0 m/s, 10 ms) in the total Lagrangian form,
# with ALE (no, solved and sinusoidal motion) and with ALE FV; coining M1
# (ALE and TL) and the Taylor bar ALE at M1 per plastic remap and split.
# Prints one line per run: W_ext and the balance over max(E(0), |W_ext|).
#
#   benchmarks/energy_balance.sh [BIN]     (default build/alesph)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(readlink -f "${1:-build/alesph}")
work=$(mktemp -d /tmp/alesph-balance.XXXXXX)
piston=(prm/box.prm --set "E - Box/Initial velocity=0;0;0"
  --set "E - Box/Face y+/Condition=velocity"
  --set "E - Box/Face y+/Velocity=0; -5*min(t/0.002,1); 0"
  --set "D - Time/End time=0.01")
ale=(--set "C - Discretisation/Formulation=ale")
tl=(--set "C - Discretisation/Formulation=total_lagrangian"
  --set "I - ALE motion/Motion=none")
run() { # name args...
  local name=$1
  shift
  "$bin" "$@" --set "G - Output/Directory=$work/$name" \
    --set "G - Output/Write VTU=false" >"$work/$name.log" 2>&1 || true
  python3 - "$work/$name/monitors.csv" "$name" <<'PY'
import csv, sys
r = list(csv.DictReader(open(sys.argv[1]), skipinitialspace=True))
E0 = float(r[0]["total_energy"]) - float(r[0]["external_work"])
W = max(abs(float(x["external_work"])) for x in r)
x = r[-1]
extra = ""
if "plastic_remap_energy" in x:
    extra = " D_plastic %.4f J (after the remap %.4f J), remap energy %.3f J, foot ux %.4e m" % (
        float(x["plastic_dissipation"]), float(x["plastic_dissipation_after_remap"]),
        float(x["plastic_remap_energy"]), float(x.get("probe_foot_ux", "nan")))
print("%-28s t = %.3g s, %d steps, W_ext %.5g J, balance / max(E0, W) %.2e%s" % (
    sys.argv[2], float(x["time"]), int(x["step"]), float(x["external_work"]),
    float(x["energy_balance"]) / max(E0, W), extra))
PY
}
run piston_tl "${piston[@]}"
run piston_ale_none "${piston[@]}" "${ale[@]}" --set "I - ALE motion/Motion=none"
run piston_ale_solved "${piston[@]}" "${ale[@]}" --set "I - ALE motion/Motion=solved"
run piston_ale_sinusoidal "${piston[@]}" "${ale[@]}" --set "I - ALE motion/Motion=sinusoidal"
run piston_ale_fv "${piston[@]}" "${ale[@]}" --set "I - ALE motion/Motion=solved" \
  --set "C - Discretisation/Method=fv"
run coining_ale_M1 prm/coining.prm
run coining_tl_M1 prm/coining.prm "${tl[@]}"
tb=(prm/taylor_bar_ale.prm --set "A - Scene/Resolution=M1")
run taylor_bar_tl_M1 "${tb[@]}" "${tl[@]}"
for remap in plastic_metric logarithmic; do
  for split in corrector stages; do
    run "taylor_bar_${remap}_${split}" "${tb[@]}" \
      --set "I - ALE motion/Plastic remap=$remap" \
      --set "I - ALE motion/Plastic remap split=$split" \
      --set "I - ALE motion/Plastic remap energy=free"
  done
  run "taylor_bar_${remap}_cfl0.3" "${tb[@]}" \
    --set "I - ALE motion/Plastic remap=$remap" --set "D - Time/CFL=0.3" \
    --set "I - ALE motion/Plastic remap energy=free"
done
rm -rf "$work"
