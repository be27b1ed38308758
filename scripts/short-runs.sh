#!/usr/bin/env bash
# Short runs of every setup and protocol (drum quick at 1 and 2 threads and paper; ledge reduced
# to its stop rule and to its cap, ledge quick; incline reduced with the tilt and the receiving
# bin, incline quick), for checking that a change keeps the results bit for bit:
#
#   scripts/short-runs.sh OLD_BINARY old/ && scripts/short-runs.sh NEW_BINARY new/
#   for f in old/*.h5; do h5diff -q "$f" "new/${f##*/}" /frames /frames || echo "${f##*/} differs"; done
#
# (h5diff is in Debian's hdf5-tools.) About 2-5 minutes on 2 cores.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 FLOWLAYER_BINARY OUT_DIR" >&2; exit 2; }
fl=$1
d=$2
mkdir -p "$d"
run() {
  local name=$1
  shift
  "$fl" simulate "$@" --overwrite --out "$d/$name.h5" >"$d/$name.log" 2>&1 || { echo "$name failed: $d/$name.log" >&2; exit 1; }
}
tiny_drum=(--fill-mass 0.002 --fill-rate 0.1 --settle 0.1 --rotate 0.1 --frame-interval 0.01)
run drum_quick drum --protocol quick "${tiny_drum[@]}" --threads 1
run drum_quick2 drum --protocol quick "${tiny_drum[@]}" --threads 2
run drum_paper drum --protocol paper --fill-mass 0.001 --fill-rate 0.1 --settle 0.03 --rotate 0.02 \
  --frame-interval 0.005 --threads 1
run ledge_reduced ledge --protocol reduced --fill-mass 0.005 --max-time 1.6 --frame-interval 0.05 --threads 1
run ledge_reduced_cap ledge --protocol reduced --fill-mass 0.005 --max-time 0.7 --frame-interval 0.05 --threads 2
run ledge_quick ledge --protocol quick --fill-mass 0.004 --width-over-d50 5 --max-time 2.3 --frames-from 1.5 \
  --frame-interval 0.1 --threads 1
run incline_reduced incline --protocol reduced --fill-mass 0.001 --rate 19 --tilt-angle 38 --after-tilt 0.5 \
  --frame-interval 0.1 --threads 1
run incline_quick incline --protocol quick --fill-mass 0.002 --periodic-width 0.008 --tilt-angle 1 --after-tilt 0.05 \
  --frame-interval 0.2 --threads 1
echo "short-runs: 8 run files in $d"
