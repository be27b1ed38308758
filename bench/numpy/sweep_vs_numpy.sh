#!/usr/bin/env bash
# `flowlayer sweep` against the numpy program algorithm1_sweep.py on one LIGGGHTS text dump:
# whole processes timed by wall clock, alternating within each round, and the ratio numpy /
# flowlayer per round and of the medians. doc/performance.md 1.8.
#
#   bench/numpy/sweep_vs_numpy.sh [BUILD_DIR]      (default build; needs flowlayer, bench_make_dump)
#
# Environment: N particles per frame (1000000), FRAMES (1), ROUNDS (5), THREADS the flowlayer
# thread counts to time, a space-separated list (1 2), WORK scratch folder (BUILD_DIR/sweep_numpy;
# the dump is made once and kept there), PYTHON (/usr/bin/python3, with python3-numpy).
set -euo pipefail

build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd)
N=${N:-1000000}
FRAMES=${FRAMES:-1}
ROUNDS=${ROUNDS:-5}
THREADS=${THREADS:-1 2}
PYTHON=${PYTHON:-/usr/bin/python3}
WORK=${WORK:-$build/sweep_numpy}
for v in N FRAMES ROUNDS; do
  [[ ${!v} =~ ^[1-9][0-9]*$ ]] || { echo "sweep_vs_numpy.sh: $v='${!v}': must be a whole number >= 1" >&2; exit 2; }
done
for t in $THREADS; do
  [[ $t =~ ^[1-9][0-9]*$ ]] || { echo "sweep_vs_numpy.sh: THREADS '$t': must be whole numbers >= 1" >&2; exit 2; }
done
fl=$build/tools/flowlayer
gen=$build/bench/bench_make_dump
for b in "$fl" "$gen"; do [[ -x $b ]] || { echo "sweep_vs_numpy.sh: $b: not built" >&2; exit 2; }; done
"$PYTHON" -c 'import numpy' 2>/dev/null || { echo "sweep_vs_numpy.sh: $PYTHON has no numpy" >&2; exit 2; }

mkdir -p "$WORK"
dump=$WORK/drum_${N}x${FRAMES}.dump
if [[ ! -s $dump ]]; then
  : >"$dump.partial"
  for ((k = 0; k < FRAMES; ++k)); do
    "$gen" --particles "$N" --seed $((k + 1)) --step $((1000 * k)) --out "$WORK/frame.dump"
    cat "$WORK/frame.dump" >>"$dump.partial"
  done
  rm -f "$WORK/frame.dump"
  mv "$dump.partial" "$dump"
fi
cat "$dump" >/dev/null  # in the page cache for every run alike

now() { date +%s.%N; }
# seconds of one whole process; its CSV in $2
timed() {
  local out=$1 t0 t1
  shift
  t0=$(now)
  "$@" >"$out"
  t1=$(now)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }'
}
run_fl() { OMP_NUM_THREADS=$1 OMP_WAIT_POLICY=passive "$fl" sweep "$dump" --drum-radius 0.042 --quiet; }
run_np() { "$PYTHON" "$here/algorithm1_sweep.py" "$dump" --drum-radius 0.042; }

echo "sweep_vs_numpy: $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)," \
  "commit $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo "dump: $dump ($FRAMES frame(s) of $N particles, $(du -m "$dump" | cut -f1) MB)"
declare -A times
for ((r = 1; r <= ROUNDS; ++r)); do
  line="round $r:"
  for t in $THREADS; do
    s=$(timed "$WORK/flowlayer.csv" run_fl "$t")
    times[fl$t]+="$s "
    line+=" flowlayer ${t}T ${s} s,"
  done
  s=$(timed "$WORK/numpy.csv" run_np)
  times[np]+="$s "
  line+=" numpy ${s} s;"
  for t in $THREADS; do
    last=$(echo "${times[fl$t]}" | awk '{ print $NF }')
    line+=" numpy / flowlayer ${t}T $(awk -v a="$s" -v b="$last" 'BEGIN { printf "%.2f", a / b }')"
  done
  echo "$line"
done
if cmp -s "$WORK/flowlayer.csv" "$WORK/numpy.csv"; then
  echo "outputs: the two CSVs are identical"
else
  echo "outputs: the two CSVs differ (compare $WORK/flowlayer.csv and $WORK/numpy.csv)"
fi
median() { tr ' ' '\n' | grep . | sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
np_med=$(echo "${times[np]}" | median)
for t in $THREADS; do
  fl_med=$(echo "${times[fl$t]}" | median)
  echo "median: flowlayer ${t} thread(s) $fl_med s, numpy $np_med s, numpy / flowlayer $(awk -v a="$np_med" -v b="$fl_med" 'BEGIN { printf "%.2f", a / b }')"
done
echo "load at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
