#!/usr/bin/env bash
# The classical displacement-based total Lagrangian SPH (the paper's CTLF,
# ref. [86]; C - Discretisation/Formulation = classical_total_lagrangian,
# doc/ctlf.md) on the Taylor bar of §11.5 (prm/taylor_bar.prm, Table 5):
# - CTLF at M1-M3 to 80 us with the instability guard as it is by default
#   (H - Stability/Clumping fraction = 1e-3): exit code, cause, time, step
#   and the guard's message;
# - the Godunov total Lagrangian form (TLF) at M1 and M2 to 40 us, the same
#   guard: it completes;
# - CTLF M1 with the clumping guard off (fraction 0): what the other checks
#   (NaN, J <= 0, energy growth, time step collapse) make of the clumped
#   state.
#   benchmarks/ctlf.sh [M1 M2 M3]
# Writes doc/results/ctlf_taylor_bar.csv (one row per run),
# doc/results/ctlf_taylor_bar_messages.txt (the guard's messages) and
# doc/results/ctlf_taylor_bar_ratio.csv/.png (the smallest neighbour
# distance ratio against time).
set -euo pipefail
cd "$(dirname "$0")/.."
B=${ALESPH_BUILD:-build}
OUT=doc/results
W=/tmp/alesph-bench/ctlf
mkdir -p "$OUT" "$W"
levels=${*:-"M1 M2 M3"}
csv=$OUT/ctlf_taylor_bar.csv
msg=$OUT/ctlf_taylor_bar_messages.txt
echo "formulation,resolution,clumping_fraction,end_time_us,exit_code,cause,t_stop_us,steps,smallest_ratio,foot_radius_mm,length_mm,wall_s" >"$csv"
: >"$msg"

run() { # name formulation resolution end_time clumping_fraction
  local name=$1 form=$2 M=$3 T=$4 f=$5 d=$W/$1 rc=0
  local start end
  start=$(date +%s.%N)
  nice "$B/alesph" prm/taylor_bar.prm --set "A - Scene/Resolution=$M" \
    --set "C - Discretisation/Formulation=$form" \
    --set "D - Time/End time=$T" \
    --set "H - Stability/Clumping fraction=$f" \
    --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false" \
    --set "G - Output/Progress interval=60" >"$d.log" 2>&1 || rc=$?
  end=$(date +%s.%N)
  if [ "$rc" != 0 ] && [ "$rc" != 3 ]; then
    echo "run $name failed (exit $rc), see $d.log" >&2
    exit 1
  fi
  { echo "== $name: $form $M, end time $T s, clumping fraction $f: exit code $rc"
    grep "^Error: Instability" "$d.log" || echo "(completed)"
    echo; } >>"$msg"
  /usr/bin/python3 - "$form" "$M" "$f" "$T" "$rc" "$d" "$start" "$end" >>"$csv" <<'PY'
import csv, re, sys
form, M, f, T, rc, d, t0, t1 = sys.argv[1:]
r = list(csv.DictReader(open(d + "/monitors.csv"), skipinitialspace=True))
log = open(d + ".log").read()
m = re.search(r"Instability at t = (\S+) s, step (\d+) \(cause: ([^)]*)\)", log)
cause, t_stop, steps = ("completed", float(r[-1]["time"]), r[-1]["step"]) \
    if m is None else (m.group(3), float(m.group(1)), m.group(2))
x = r[-1]
# the monitors hold the ratio at the start of each step written; the
# clumping guard's message holds the one that stopped the run
ratio = min(float(row["min_neighbour_distance_ratio"]) for row in r)
q = re.search(r"(\S+) of their referential distance", log)
if q is not None:
    ratio = min(ratio, float(q.group(1)))
print(f"{form},{M},{f},{float(T)*1e6:g},{rc},{cause},{t_stop*1e6:.3f},{steps},"
      f"{ratio:.3g},{(3.2e-3 + float(x['probe_foot_ux'])) * 1e3:.3f},"
      f"{(32.4e-3 + float(x['probe_top_uz'])) * 1e3:.3f},"
      f"{float(t1) - float(t0):.1f}")
PY
  tail -1 "$csv"
}

names=()
for M in $levels; do
  run "ctlf_$M" classical_total_lagrangian "$M" 80e-6 1e-3
  names+=("ctlf_$M")
done
for M in M1 M2; do
  case " $levels " in *" $M "*) ;; *) continue ;; esac
  run "tlf_$M" total_lagrangian "$M" 40e-6 1e-3
  names+=("tlf_$M")
done
case " $levels " in *" M1 "*)
  run ctlf_M1_unguarded classical_total_lagrangian M1 80e-6 0
  names+=(ctlf_M1_unguarded) ;;
esac

# the smallest neighbour distance ratio against time, every run
/usr/bin/python3 - "$W" "$OUT" "${names[@]}" <<'PY'
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
W, OUT, names = sys.argv[1], sys.argv[2], sys.argv[3:]
rows = []
fig, ax = plt.subplots(figsize=(7, 4.5))
for n in names:
    r = list(csv.DictReader(open(f"{W}/{n}/monitors.csv"), skipinitialspace=True))
    k = max(1, len(r) // 400)
    keep = r[::k] + ([r[-1]] if (len(r) - 1) % k else [])
    t = [float(x["time"]) * 1e6 for x in keep]
    q = [float(x["min_neighbour_distance_ratio"]) for x in keep]
    rows += [(n, a, b) for a, b in zip(t, q)]
    label = n.replace("ctlf", "CTLF").replace("tlf", "TLF").replace("_", " ")
    ax.semilogy(t, q, ("--" if n.startswith("tlf") else "-"), label=label)
ax.axhline(1e-3, color="k", lw=0.8, ls=":")
ax.text(1, 1.3e-3, "H - Stability/Clumping fraction = 1e-3", fontsize=8)
ax.set_xlabel("t [us]")
ax.set_ylabel("min |x_b - x_a| / |chi_b - chi_a| over the pairs")
ax.set_title("Taylor bar (Table 5): CTLF against the Godunov TLF")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(f"{OUT}/ctlf_taylor_bar_ratio.png", dpi=120)
with open(f"{OUT}/ctlf_taylor_bar_ratio.csv", "w") as f:
    f.write("run,time_us,min_neighbour_distance_ratio\n")
    for n, a, b in rows:
        f.write(f"{n},{a:.5f},{b:.5g}\n")
PY
echo "wrote $csv, $msg, $OUT/ctlf_taylor_bar_ratio.{csv,png}"
