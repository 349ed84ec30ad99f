#!/usr/bin/env bash
# The Taylor bar (§11.5, Table 5), every method, one chart (issue 25, item
# 4): foot radius error against 7.0 mm versus whole-process wall time, at
# M1-M3 on 1 and 2 ranks, with the peers of ../shared/reference/README.md.
#
#   benchmarks/taylor_bar_methods.sh
#   METHODS="tl_sph ale_sph" LEVELS="M1" RANKS="1" benchmarks/taylor_bar_methods.sh
#   FORCE=1 CSV=/tmp/tbm_test.csv LEVELS=M1 RANKS=1 benchmarks/taylor_bar_methods.sh
#
# Methods (each to 80 us, everything else as in its prm file):
#   tl_sph   prm/taylor_bar.prm (Godunov total Lagrangian SPH)
#   ale_sph  prm/taylor_bar_ale.prm (ALE SPH, the solved material motion)
#   ctlf     prm/taylor_bar.prm, C - Discretisation/Formulation =
#            classical_total_lagrangian (doc/ctlf.md): the instability
#            guard stops it (exit code 3); its time, step and last radius
#            are recorded with status "stopped (cause)"
#   tl_fv    prm/taylor_bar.prm, C - Discretisation/Method = fv (doc/fv.md)
#   ale_fv   prm/taylor_bar_ale.prm, C - Discretisation/Method = fv
#   tl_sph_multirate: tl_sph with D - Time/Time stepping = multirate
#            (ours, doc/multirate.md; the FV one is refused since the
#            2026-12-23 set, where tl_fv_multirate stopped at M2 and M3)
# (tl and ale are accepted for tl_sph and ale_sph.)
#
# Wall time: the whole `mpirun -np N alesph ...` command (on 1 rank too),
# start-up included. Each case appends one row to $CSV (default
# doc/results/taylor_bar_methods.csv); a case whose row is there already
# (same method, resolution, ranks and commit) is skipped, so the set can be
# run in pieces. The commit is the last one that changed what the binary
# computes (source/, include/, applications/, CMakeLists.txt and the two prm
# files), "+dirty" if those have uncommitted changes: committing results
# between pieces does not restart the set. The binary is brought up to date
# first (cmake --build $B --target alesph -j2; BUILD=0 skips it).
#
# Load: before each case the script waits (up to WAIT seconds, default 300)
# until the CPUs are idle: at most MAX_BUSY (default 0.05) of the machine's
# CPU time busy over 3 s (/proc/stat; the 1-minute load average lags a run
# just finished by a minute or more, so it is not the test). If they are
# not, the script warns and stops (exit code 4) without running the case:
# rerun it later and it resumes. FORCE=1 runs at once at any load (for
# checks of the script; such wall times are not timings). The busy fraction
# and the load averages at the start of each case are recorded in the row
# (load_avg: "busy B load L1 L5 L15", the 1/5/15-minute averages) and FORCE in `forced`.
#
# At the end, scripts/plot_taylor_bar_methods.py draws the chart from the
# CSV to the same name with .png (doc/results/taylor_bar_methods.png).
set -uo pipefail
cd "$(dirname "$0")/.."
B=${B:-build}
CSV=${CSV:-doc/results/taylor_bar_methods.csv}
METHODS=${METHODS:-"tl_sph ale_sph ctlf tl_fv ale_fv tl_sph_multirate"}
LEVELS=${LEVELS:-"M1 M2 M3"}
RANKS=${RANKS:-"1 2"}
FORCE=${FORCE:-0}
WAIT=${WAIT:-300}
MAX_BUSY=${MAX_BUSY:-0.05}
W=/tmp/alesph-bench/taylor_bar_methods
PY=/usr/bin/python3
H=scripts/taylor_bar_results.py
mkdir -p "$W" "$(dirname "$CSV")"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

if [ "${BUILD:-1}" != 0 ]; then
  cmake --build "$B" --target alesph -j2 >"$W/build.log" 2>&1 ||
    { echo "the build failed, see $W/build.log" >&2; exit 1; }
fi
code="source include applications CMakeLists.txt prm/taylor_bar.prm prm/taylor_bar_ale.prm"
# shellcheck disable=SC2086
commit=$(git log -1 --format=%h -- $code)
# shellcheck disable=SC2086
git diff --quiet HEAD -- $code || commit="$commit+dirty"

if [ ! -s "$CSV" ]; then
  { echo "# benchmarks/taylor_bar_methods.sh: Taylor bar to 80 us, whole-process wall time; machine: $(nproc) cores $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
    $PY $H header; } >"$CSV"
fi

method_args() { # method -> prm file and --set assignments, one a line
  case $1 in
    tl_sph) printf '%s\n' prm/taylor_bar.prm "C - Discretisation/Method=sph" ;;
    ale_sph) printf '%s\n' prm/taylor_bar_ale.prm "C - Discretisation/Method=sph" ;;
    ctlf) printf '%s\n' prm/taylor_bar.prm "C - Discretisation/Method=sph" \
      "C - Discretisation/Formulation=classical_total_lagrangian" ;;
    tl_fv) printf '%s\n' prm/taylor_bar.prm "C - Discretisation/Method=fv" ;;
    ale_fv) printf '%s\n' prm/taylor_bar_ale.prm "C - Discretisation/Method=fv" ;;
    tl_sph_multirate) printf '%s\n' prm/taylor_bar.prm "C - Discretisation/Method=sph" \
      "D - Time/Time stepping=multirate" ;;
    *) return 1 ;;
  esac
}

busy() { # busy fraction of all CPUs over 3 s
  local a b
  a=($(head -1 /proc/stat)); sleep 3; b=($(head -1 /proc/stat))
  awk -v u=$((b[1] + b[2] + b[3] + b[6] + b[7] - a[1] - a[2] - a[3] - a[6] - a[7])) \
      -v t=$((b[1] + b[2] + b[3] + b[4] + b[5] + b[6] + b[7] - a[1] - a[2] - a[3] - a[4] - a[5] - a[6] - a[7])) \
      'BEGIN { printf "%.3f", (t > 0 ? u / t : 0) }'
}
above() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a > b) }'; }

methods=()
for m in $METHODS; do
  case $m in tl) m=tl_sph ;; ale) m=ale_sph ;; esac
  method_args $m >/dev/null ||
    { echo "unknown method '$m' (tl_sph ale_sph ctlf tl_fv ale_fv tl_sph_multirate)" >&2; exit 1; }
  methods+=("$m")
done

failed=0
for m in "${methods[@]}"; do
  mapfile -t spec < <(method_args $m)
  for M in $LEVELS; do
    for np in $RANKS; do
      if $PY $H has "$CSV" $m $M $np "$commit"; then
        echo "$m $M $np rank(s), commit $commit: in $CSV already, skipped" >&2
        continue
      fi
      if [ "$FORCE" != 1 ]; then
        waited=0
        b=$(busy)
        while above "$b" "$MAX_BUSY" && [ $waited -lt "$WAIT" ]; do
          sleep 7
          waited=$((waited + 10))
          b=$(busy)
        done
        if above "$b" "$MAX_BUSY"; then
          echo "WARNING: the CPUs are $b busy (above $MAX_BUSY) after ${WAIT} s of waiting: $m $M on $np rank(s) not timed, stopping; run again on an idle machine (it resumes), or FORCE=1 to time it anyway" >&2
          exit 4
        fi
      fi
      b=$(busy)
      load="busy $b load $(cut -d' ' -f1-3 /proc/loadavg)"
      if above "$b" "$MAX_BUSY"; then
        echo "WARNING: the CPUs are $b busy at the start of $m $M on $np rank(s): FORCE=1, timed anyway (recorded in the row; not a timing)" >&2
      fi
      d=$W/${m}_${M}_np$np
      rm -rf "$d"
      args=("${spec[0]}" --set "A - Scene/Resolution=$M"
        --set "G - Output/Directory=$d" --set "G - Output/Write VTU=false")
      for s in "${spec[@]:1}"; do args+=(--set "$s"); done
      date=$(date -u +%Y-%m-%dT%H:%MZ)
      rc=0
      start=$(date +%s.%N)
      mpirun -np "$np" "$B/alesph" "${args[@]}" >"$d.log" 2>&1 || rc=$?
      end=$(date +%s.%N)
      wall=$(echo "$end - $start" | bc)
      if row=$($PY $H row $m $M $np $rc "$wall" "$date" "$commit" "$load" "$FORCE" "$d"); then
        echo "$row" >>"$CSV"
        echo "$row" >&2
      else
        echo "$m $M on $np rank(s): exit code $rc, not recorded (see $d.log)" >&2
        failed=1
      fi
    done
  done
done
$PY scripts/plot_taylor_bar_methods.py "$CSV" "${CSV%.csv}.png"
exit $failed
