#!/usr/bin/env bash
# VTU against HDF5 output (issue 25, doc/large_runs.md "HDF5 output"): the
# unit-cube box of N^3 particles at rest (the box scene's defaults), 20
# steps on 2 ranks, one output every 10 steps (t = 0, step 10, step 20),
# once without output, once with Format = vtu, once with hdf5. Prints one
# table row per run: bytes per particle of one output, the TimerOutput
# "output" row (seconds, share of the run), the run's wall time, and the
# peak RSS of each rank (/usr/bin/time %M). With MOVING=1 the box starts
# with the sine velocity of benchmarks/large_box_monitors.sh (fields that
# are not all zero, as VTU's zlib sees them in a real run).
#
#   benchmarks/output_formats.sh ALESPH N [N...]      (in a scratch directory)
#   FORMATS="vtu hdf5" benchmarks/output_formats.sh ...  (some of the three)

set -euo pipefail
bin=$(readlink -f "$1")
shift
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
velocity="0; 0; 0"
[ "${MOVING:-0}" = 1 ] && velocity="sin(pi*y); sin(pi*z); sin(pi*x)"
echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(free -g | awk '/Mem:/{print $2}') GB," \
  "load before: $(cut -d' ' -f1-3 /proc/loadavg), initial velocity: $velocity"
echo "| particles | format | bytes/particle/output | output s | output share | run wall s | peak RSS rank 0 / 1 MB | load after |"
echo "|---|---|---|---|---|---|---|---|"
for n in "$@"; do
  box=(--set "A - Scene/Scene=box" --set "E - Box/Particles per direction=$n,$n,$n"
       --set "E - Box/Lower corner=0,0,0" --set "E - Box/Upper corner=1,1,1"
       --set "E - Box/Initial velocity=$velocity" --set "D - Time/End time=100")
  # the step: a probe of one step, no output
  rm -rf "probe-$n"
  mpirun -np 2 "$bin" "${box[@]}" --set "D - Time/Maximum steps=1" \
    --set "G - Output/Write VTU=false" --set "G - Output/Directory=probe-$n" >/dev/null
  dt=$(awk -F, 'NR==3{print $3}' "probe-$n/monitors.csv")
  interval=$(python3 -c "print(repr(10 * $dt * (1 - 1e-6)))")
  for format in ${FORMATS:-none vtu hdf5}; do
    out="out-$n-$format"
    rm -rf "$out" "$out.time."* "$out.log"
    sets=(--set "D - Time/Maximum steps=20" --set "G - Output/Output interval=$interval"
          --set "G - Output/Directory=$out")
    if [ "$format" = none ]; then
      sets+=(--set "G - Output/Write VTU=false")
    else
      sets+=(--set "G - Output/Format=$format")
    fi
    mpirun -np 2 sh -c '/usr/bin/time -f "%M" -o "$0.time.$OMPI_COMM_WORLD_RANK" "$@"' \
      "$out" "$bin" "${box[@]}" "${sets[@]}" > "$out.log" 2>&1
    python3 - "$n" "$format" "$out" <<'EOF'
import glob, os, re, sys
n, fmt, out = int(sys.argv[1]), sys.argv[2], sys.argv[3]
log = open(out + ".log").read()
row = re.search(r"\| output\s+\|\s+(\d+) \|\s+([0-9.e+-]+)s \|\s+([0-9.]+)%", log)
wall = re.search(r"Total wallclock time elapsed since start\s+\|\s+([0-9.e+-]+)s", log)
calls, secs, share = (row.group(1), row.group(2), row.group(3) + "%") if row else ("0", "-", "-")
files = [f for f in glob.glob(os.path.join(out, "solution_0001*")) if ".tmp" not in f]
size = sum(os.path.getsize(f) for f in files) / n ** 3 if files else 0
rss = [int(open("%s.time.%d" % (out, r)).read().split()[-1]) // 1024 for r in (0, 1)]
load = open("/proc/loadavg").read().split()[0]
print("| %d | %s | %s | %s (%s calls) | %s | %s | %d / %d | %s |" % (
    n ** 3, fmt, "%.1f" % size if files else "-", secs, calls, share,
    wall.group(1) if wall else "?", rss[0], rss[1], load))
EOF
  done
done
