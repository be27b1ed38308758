#!/usr/bin/env bash
# scripts/drum-campaign.sh, tiny: two seeds, one speed, a 2 g bed; the summary must report the
# mean ± 95 % CI over the two repetitions, and a second call must reuse every file.
set -euo pipefail
fl=$1
src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export FL=$fl SEEDS="1 2" RPMS="60" ROTATE=0.03 SKIP=0 KPI_FROM=0 FRAME_INTERVAL=0.005 THREADS=1
export FILL="--fill-mass 0.002 --fill-rate 0.1 --settle 0.1"
"$src/scripts/drum-campaign.sh" "$dir/c" > "$dir/log1" 2>&1 || { cat "$dir/log1"; exit 1; }
grep -q "over 2 repetitions" "$dir/c/campaign.txt" || { cat "$dir/c/campaign.txt"; exit 1; }
grep -q "CoI @ 60 rpm" "$dir/c/campaign.txt"
for f in bed_s1.h5 bed_s2.h5 run_s1_60rpm.h5 run_s2_60rpm.h5 kpi_60rpm.csv; do
  [ -s "$dir/c/$f" ] || { echo "missing $f"; exit 1; }
done
before=$(stat -c %Y "$dir/c/run_s1_60rpm.h5")
"$src/scripts/drum-campaign.sh" "$dir/c" > "$dir/log2" 2>&1 || { cat "$dir/log2"; exit 1; }
if grep -q "== seed" "$dir/log2"; then echo "second call re-ran a finished run"; exit 1; fi
[ "$(stat -c %Y "$dir/c/run_s1_60rpm.h5")" = "$before" ]
echo "drum campaign smoke: ok"
