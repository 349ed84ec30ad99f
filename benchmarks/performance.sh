#!/usr/bin/env bash
# The performance suite of issue 10, one command:
#
#   benchmarks/performance.sh [--quick]
#
# 1. Particle-stage throughput of the time loop (benchmarks/throughput.cc)
#    on the unit box at 22^3 = 10 648 and 47^3 = 103 823 particles, 1 and 2
#    ranks, for
#    - tl           total Lagrangian, neo-Hookean (the default material)
#    - tl-copper    total Lagrangian, neo-Hookean with the Taylor bar's
#                   copper, box driven at 200 m/s (the elastic reference
#                   of the plastic stage)
#    - tl-plastic   the same with Hencky von Mises plasticity (~99% of the
#                   particles flow in every step)
#    - ale-thermal  ALE with the prescribed motion (79), Mie-Gruneisen
#    - ale-plastic  ALE with the prescribed motion, Hencky plasticity and
#                   the plastic remap (74), copper at 200 m/s
#    Particle-stage updates per second = particles x 3 stages x steps /
#    wall time of the steps; stored-pair evaluations per second = stored
#    pairs x 3 x steps / wall. Best of REPEATS (default 2) runs.
# 2. Whole-process wall time (/usr/bin/time, start-up and set-up included)
#    of prm/taylor_bar.prm and prm/taylor_bar_ale.prm at M1 and
#    prm/twisting_column.prm at M3, 1 and 2 ranks, with the prm files'
#    own output settings (VTU off: G - Output/Write VTU=false); the share
#    of the solver's wall time in the monitor rows ("monitors") and in the
#    instability guard's energy sums ("energy check") from the TimerOutput
#    table, and the start-up time of the binary (alesph --help).
#
# Writes doc/results/performance.csv and doc/results/performance.png.
# --quick: 1e4 particles only, REPEATS=1, and the Taylor bars to 20 us
# (for trying the script, not for doc/performance.md). --plot: only redraw
# the PNG from the CSV.
# BUILD (default build/) is the build directory.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
quick=""
plot_only=""
[ "${1:-}" = "--quick" ] && quick=1
[ "${1:-}" = "--plot" ] && plot_only=1
repeats=${REPEATS:-2}
[ -n "$quick" ] && repeats=1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
csv=doc/results/performance.csv
mkdir -p doc/results
measure() {
work=$(mktemp -d /tmp/alesph-performance.XXXXXX)
echo "kind,case,formulation,ranks,particles,pairs,steps,wall_s,updates_per_s,pair_evals_per_s,setup_s,plastic_share,monitors_share,energy_check_share" >"$csv"

cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
echo "machine: $(nproc) cores, $cpu; $(date -u +%Y-%m-%dT%H:%MZ); load $(cut -d' ' -f1-3 /proc/loadavg)"

# --- 1. stage throughput ---------------------------------------------------
sizes="22 47"
[ -n "$quick" ] && sizes="22"
for form in tl tl-copper tl-plastic ale-thermal ale-plastic; do
  for n in $sizes; do
    steps=30
    [ "$n" = 47 ] && steps=10
    for ranks in 1 2; do
      best=""
      for r in $(seq "$repeats"); do
        line=$(mpirun -np "$ranks" "$build/alesph_throughput" box "$n" "$steps" "$form" | tail -1)
        wall=$(echo "$line" | cut -d, -f6)
        if [ -z "$best" ] || python3 -c "import sys; sys.exit(0 if $wall < $(echo "$best" | cut -d, -f6) else 1)"; then
          best=$line
        fi
      done
      IFS=, read -r name rk np pairs st wall ups setup share <<<"$best"
      setup=${setup#setup_s=}
      share=${share#plastic_share=}
      pps=$(python3 -c "print(f'{3 * $pairs * $st / $wall:.4g}')")
      echo "stage,box $n,$form,$rk,$np,$pairs,$st,$wall,$ups,$pps,$setup,$share,," >>"$csv"
      echo "stage  $form box $n ($np particles) $rk rank(s): $ups updates/s, $pps pair evaluations/s, set-up $setup s"
    done
  done
done

# --- 2. whole process ----------------------------------------------------
startup=$( { /usr/bin/time -f "%e" "$build/alesph" --help >/dev/null; } 2>&1 | tail -1)
echo "process start-up (alesph --help): $startup s"
echo "process,alesph --help,-,1,0,0,0,$startup,,,,,," >>"$csv"
tb_end=()
[ -n "$quick" ] && tb_end=(--set "D - Time/End time=2e-5")
cases=(
  "taylor_bar M1|prm/taylor_bar.prm|A - Scene/Resolution=M1|total_lagrangian"
  "taylor_bar_ale M1|prm/taylor_bar_ale.prm|A - Scene/Resolution=M1|ale (solved motion)"
  "twisting_column M3|prm/twisting_column.prm|A - Scene/Resolution=M3|total_lagrangian"
)
for c in "${cases[@]}"; do
  IFS='|' read -r name prm res form <<<"$c"
  for ranks in 1 2; do
    out="$work/$(echo "$name" | tr ' ' _)_np$ranks"
    args=("$prm" --set "$res" --set "G - Output/Directory=$out" --set "G - Output/Write VTU=false")
    [[ "$name" == taylor* ]] && args+=("${tb_end[@]}")
    wall=$( { /usr/bin/time -f "%e" mpirun -np "$ranks" "$build/alesph" "${args[@]}" >"$out.log"; } 2>&1 | tail -1)
    read -r steps np solver mon chk <<<"$(python3 - "$out.log" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
steps = re.search(r"in (\d+) steps", text).group(1)
np_ = re.search(r"scene \S+, (\d+) particles", text).group(1)
total = float(re.search(r"Total wallclock time elapsed since start\s*\|\s*([\d.e+-]+)s", text).group(1))
def section(name):
    m = re.search(r"\| " + re.escape(name) + r"\s*\|\s*\d+\s*\|\s*([\d.e+-]+)s", text)
    return float(m.group(1)) if m else 0.0
print(steps, np_, total, f"{section('monitors') / total:.4f}", f"{section('energy check') / total:.4f}")
EOF
)"
    echo "process,$name,$form,$ranks,$np,,$steps,$wall,,,,,$mon,$chk" >>"$csv"
    echo "process $name $ranks rank(s): $wall s whole process ($steps steps, solver $solver s; monitors $mon, energy check $chk of the solver's time)"
  done
done
rm -rf "$work"
}
[ -z "$plot_only" ] && measure

/usr/bin/python3 - "$csv" doc/results/performance.png <<'EOF'
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rows = list(csv.DictReader(open(sys.argv[1])))
stage = [r for r in rows if r["kind"] == "stage"]

fig, ax = plt.subplots(1, 2, figsize=(13, 5))
forms = list(dict.fromkeys(r["formulation"] for r in stage))
keys = list(dict.fromkeys((r["particles"], r["ranks"]) for r in stage))
w = 0.8 / max(len(keys), 1)
for j, (np_, rk) in enumerate(keys):
    ys = []
    for f in forms:
        v = [float(r["updates_per_s"]) for r in stage if r["formulation"] == f and r["particles"] == np_ and r["ranks"] == rk]
        ys.append(v[0] / 1e6 if v else 0)
    ax[0].bar([i + j * w for i in range(len(forms))], ys, w, label=f"{int(np_):,} particles, {rk} rank(s)")
ax[0].axhline(3.0, color="k", ls="--", lw=0.8)
ax[0].axhline(1.6, color="k", ls=":", lw=0.8)
ax[0].text(-0.4, 3.05, "target TL 1e5, 2 ranks", ha="left", fontsize=8)
ax[0].text(-0.4, 1.65, "target TL 1e5, 1 rank", ha="left", fontsize=8)
ax[0].set_ylim(0, 3.6)
ax[0].set_xticks([i + 0.4 - w / 2 for i in range(len(forms))])
ax[0].set_xticklabels(forms)
ax[0].set_ylabel("M particle-stage updates / s")
ax[0].set_title("stage throughput (unit box)")
ax[0].legend(fontsize=8, loc="upper right")
cases = list(dict.fromkeys(r["case"] for r in rows if r["kind"] == "process" and r["case"] != "alesph --help"))
for j, rk in enumerate(["1", "2"]):
    ys = []
    for c in cases:
        v = [float(r["wall_s"]) for r in rows if r["kind"] == "process" and r["case"] == c and r["ranks"] == rk]
        ys.append(v[0] if v else 0)
    ax[1].bar([i + j * 0.4 for i in range(len(cases))], ys, 0.4, label=f"{rk} rank(s)")
start = [float(r["wall_s"]) for r in rows if r["case"] == "alesph --help"]
if start:
    ax[1].axhline(start[0], color="r", ls=":", lw=0.8)
    ax[1].text(-0.2, start[0] * 1.1, f"start-up alone {start[0]:.2f} s", color="r", fontsize=8)
ax[1].set_yscale("log")
ax[1].set_xticks([i + 0.2 for i in range(len(cases))])
ax[1].set_xticklabels(cases)
ax[1].set_ylabel("whole-process wall time [s]")
ax[1].set_title("time to solution")
ax[1].legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
EOF
echo "wrote $csv and doc/results/performance.png"
