#!/usr/bin/env bash
# How strong a material motion coining's tool edge takes
# (doc/ale_plasticity.md): prm/coining.prm (Table 7, ALE with the solved
# motion, alpha = gamma = 1) once per zeta of (42) (mu_hat = zeta mu;
# Table 7 prints zeta = 1) and per F bar stretch limit (0: none, the F-bar
# as printed; the prm file's 1) at the resolutions given, 1 rank, to 600
# us or the instability guard's stop, with the plastic remap $REMAP
# (default plastic_metric, the printed (74)). One CSV row per run: how far it got, why it
# stopped, the probe of Fig. 26, the range of J_Psi (how far the material
# motion moved the particles), the largest eps_p and J, the smallest
# neighbour distance ratio. Writes $OUT (default doc/results/coining_zeta.csv).
#   benchmarks/coining_zeta.sh [M1 M2 ...]   (default M1)
#   ZETAS="0.1 0.3 1" LIMITS=0 benchmarks/coining_zeta.sh M1 M2
set -euo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
W=/tmp/alesph-coining-zeta
OUT=${OUT:-doc/results/coining_zeta.csv}
ZETAS=${ZETAS:-"0.02 0.1 0.2 0.3 0.5 0.7 1"}
LIMITS=${LIMITS:-"0 1"}
REMAP=${REMAP:-plastic_metric} # I - ALE motion/Plastic remap
res=("$@"); [ ${#res[@]} -eq 0 ] && res=(M1)
mkdir -p $W doc/results
{
  echo "# $(date -u +%F\ %H:%M) UTC, $(uname -n), $(git rev-parse --short HEAD), 1 rank, prm/coining.prm with I - ALE motion/Zeta and F bar stretch limit set, Plastic remap = $REMAP"
  echo "resolution, zeta, f_bar_stretch_limit, reached_us, steps, probe_ux_mm, probe_uy_mm, J_Psi_min, J_Psi_max, eps_p_max, J_max, min_neighbour_ratio, wall_s, stopped_by"
  for M in "${res[@]}"; do
    for l in $LIMITS; do
      for z in $ZETAS; do
        d=$W/${M}_${z}_$l
        rm -rf $d
        s0=$(date +%s.%N)
        $B/alesph prm/coining.prm --set "A - Scene/Resolution=$M" \
          --set "I - ALE motion/Zeta=$z" \
          --set "I - ALE motion/F bar stretch limit=$l" \
          --set "I - ALE motion/Plastic remap=$REMAP" \
          --set "G - Output/Directory=$d" > $d.log 2>&1 || true
        s1=$(date +%s.%N)
        why=$(grep -oE '\(cause: [^)]*\)' $d.log | head -1 | tr -d '(),' || true)
        echo "$M, $z, $l, $(/usr/bin/python3 scripts/coining_state.py $d), $(printf %.1f "$(echo "$s1 - $s0" | bc)"), ${why:-reached the end}"
      done
    done
  done
} | tee $OUT
