#!/usr/bin/env bash
# A short version of the README's main job (scripts/main-job.sh with a 2 g fill and 0.06 s of
# rotation, all of it start-up: the KPIs from every frame): every output exists and is well formed.
set -euo pipefail
fl=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
FL="$fl" OUT="$out" KPI_FROM=0 ROTATE=0.06 FILL_MASS=0.002 SETTLE=0.05 FRAME_INTERVAL=0.01 \
  bash "$src/scripts/main-job.sh" > "$out/log.txt" 2>&1 || { cat "$out/log.txt"; exit 1; }
fail() { echo "main job smoke: $*"; cat "$out/log.txt"; exit 1; }
for f in drum.h5 drum.h5.xdmf layer.csv sweep.csv quiver.csv regime.txt kpi.csv kpi.txt surface.csv \
         layer.png quiver.png surface.png layer.png.gp; do
  [ -s "$out/$f" ] || fail "$f missing or empty"
done
[ "$(head -1 "$out/layer.csv")" = "time,vmin,vmax,n_flowing,d_mean,v_mean,theta_deg,h,I,regime" ] \
  || fail "layer.csv header: $(head -1 "$out/layer.csv")"
# 55 intervals per frame, at least 3 frames.
rows=$(($(wc -l < "$out/layer.csv") - 1))
[ $((rows % 55)) -eq 0 ] && [ "$rows" -ge 165 ] || fail "layer.csv has $rows rows (want 55 per frame, >= 3 frames)"
[ "$(tail -n +2 "$out/sweep.csv" | wc -l)" -eq 55 ] || fail "sweep.csv must have 55 interval rows"
grep -q "nan" "$out/layer.csv" && fail "NaN in layer.csv"
for p in layer quiver surface; do
  [ "$(head -c 4 "$out/$p.png" | od -An -tx1 | tr -d ' ')" = "89504e47" ] || fail "$p.png is not a PNG"
done
grep -q "^60," "$out/regime.txt" || fail "regime table lacks 60 rpm"
grep -q "CoI" "$out/kpi.txt" || fail "kpi.txt lacks the CoI"
echo "main job smoke: all outputs present and well formed ($rows layer rows)"
