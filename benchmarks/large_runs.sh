#!/usr/bin/env bash
# Large runs (issue 12, doc/large_runs.md): set-up time per phase, memory per
# particle and ghost traffic of unit-cube boxes (benchmarks/large_runs.cc),
# into doc/results/large_runs.csv and doc/results/large_runs_*.png.
#
#   benchmarks/large_runs.sh [BUILD_DIR] [--big] [--quick]
#
# Runs (total Lagrangian, neo-Hookean, 10 steps each):
# - 22^3, 47^3, 100^3 particles (1e4, 1e5, 1e6) on 1 and 2 ranks;
# - the formulations tl, tl-thermal, ale, ale-thermal at 47^3 on 2 ranks;
# - weak scaling at ~1.25e5 particles per rank on 1, 2, 4 and 8 ranks
#   (4 and 8 oversubscribed on a 2-core machine: their times mean nothing,
#   their ghost counts, messages and bytes are what a cluster would see);
# - with --big: 171^3 = 5.0e6 particles on 2 ranks.
# --quick: only 22^3 and 47^3 (for trying the script).
# Every line of the CSV is one run; the header comment says when, where and
# with which command it was made.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
big=""
quick=""
for a in "$@"; do
  case "$a" in
    --big) big=1 ;;
    --quick) quick=1 ;;
    *) build=$a ;;
  esac
done
bin=$(readlink -f "$build/alesph_large_runs")
[ -x "$bin" ] || { echo "no $bin (cmake --build $build --target alesph_large_runs)" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=doc/results
mkdir -p "$out"
csv=$out/large_runs.csv
tmp=$(mktemp -d /tmp/alesph-large.XXXXXX)

runs=() # "tag ranks N formulation"
sizes="22 47 100"
[ -n "$quick" ] && sizes="22 47"
for n in $sizes; do
  for r in 1 2; do runs+=("size $r $n tl"); done
done
for f in tl-thermal ale ale-thermal; do runs+=("formulation 2 47 $f"); done
if [ -z "$quick" ]; then
  runs+=("weak 1 50 tl" "weak 2 63 tl" "weak 4 79 tl" "weak 8 100 tl")
fi
[ -n "$big" ] && runs+=("big 2 171 tl")

i=0
for run in "${runs[@]}"; do
  read -r tag ranks n form <<<"$run"
  echo "run: $tag, $ranks ranks, $n^3, $form" >&2
  mpirun --oversubscribe -np "$ranks" "$bin" "$n" 10 "$form" \
    >"$tmp/$i.txt" 2>"$tmp/$i.err" || {
    echo "failed: $run" >&2
    tail -5 "$tmp/$i.err" >&2
    exit 1
  }
  echo "tag=$tag" >>"$tmp/$i.txt"
  i=$((i + 1))
done

machine="$(uname -n), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores, $(free -g | awk '/Mem:/{print $2}') GiB"
"${PYTHON:-/usr/bin/python3}" - "$tmp" "$i" "$csv" "$out" "$machine" "benchmarks/large_runs.sh $*" <<'EOF'
import sys, datetime
tmp, n, csv, out, machine, command = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6]
rows = []
for i in range(n):
    d = {}
    for line in open(f"{tmp}/{i}.txt"):
        if "=" in line:
            k, v = line.strip().split("=", 1)
            d[k] = v
    rows.append(d)
keys = []
for r in rows:
    for k in r:
        if k not in keys:
            keys.append(k)
first = ["tag", "formulation", "ranks", "particles"]
keys = first + [k for k in keys if k not in first]
date = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
with open(csv, "w") as f:
    f.write(f"# {date}; {machine}; command: {command}\n")
    f.write(",".join(keys) + "\n")
    for r in rows:
        f.write(",".join(r.get(k, "") for k in keys) + "\n")
print(f"wrote {csv}")

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fl = lambda r, k: float(r.get(k, 0) or 0)
size = [r for r in rows if r["tag"] == "size"]
phases = [k for k in keys if k.startswith("phase.")]
fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
labels = [f"{int(fl(r,'particles')):.1e}\n{r['ranks']} rk" for r in size]
bottom = [0.0] * len(size)
for p in phases:
    v = [1e6 * fl(r, p) / fl(r, "particles") for r in size]
    ax[0].bar(labels, v, bottom=bottom, label=p[6:])
    bottom = [b + x for b, x in zip(bottom, v)]
ax[0].plot(labels, [fl(r, "setup_us_per_particle") for r in size], "k_", ms=30, label="Solver::setup (all)")
ax[0].axhline(5, color="r", ls="--", lw=1, label="target 5 us")
ax[0].set_ylabel("set-up [us per particle] (max over ranks)")
ax[0].legend(fontsize=7)
ax[0].set_title("set-up per phase (graph builder)")
parts = [k for k in keys if k.startswith("graph.") or k.startswith("state.")]
bottom = [0.0] * len(size)
for p in parts:
    v = [fl(r, p) for r in size]
    if max(v) < 20:
        continue
    ax[1].bar(labels, v, bottom=bottom, label=p)
    bottom = [b + x for b, x in zip(bottom, v)]
ax[1].plot(labels, [fl(r, "bytes_per_particle") for r in size], "k_", ms=30, label="peak RSS - base")
ax[1].axhline(4096, color="r", ls="--", lw=1, label="target 4 kB")
ax[1].set_ylabel("bytes per particle")
ax[1].legend(fontsize=7)
ax[1].set_title("memory per particle (TL elastic)")
fig.suptitle(f"alesph large runs, {date}, {machine}", fontsize=8)
fig.tight_layout()
fig.savefig(f"{out}/large_runs_setup_memory.png", dpi=110)
weak = [r for r in rows if r["tag"] == "weak"]
if weak:
    fig, ax = plt.subplots(1, 3, figsize=(12, 3.8))
    R = [int(r["ranks"]) for r in weak]
    ax[0].plot(R, [fl(r, "ghosts_mean") / fl(r, "owned_max") for r in weak], "o-")
    ax[0].set_title("ghosts / owned per rank"); ax[0].set_xlabel("ranks")
    ax[1].plot(R, [fl(r, "messages_per_update") / int(r["ranks"]) for r in weak], "o-")
    ax[1].set_title("messages per ghost update per rank"); ax[1].set_xlabel("ranks")
    ax[2].plot(R, [fl(r, "bytes_per_stage") / int(r["ranks"]) / 1e6 for r in weak], "o-")
    ax[2].set_title("MB sent per stage per rank"); ax[2].set_xlabel("ranks")
    fig.suptitle(f"weak scaling, ~1.25e5 particles per rank, {date}, {machine}", fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{out}/large_runs_weak.png", dpi=110)
EOF
rm -rf "$tmp"
