#!/usr/bin/env bash
# The main job on built-in defaults: fill the paper's rotating drum (27.5 g of the Table 4
# PSD), rotate it at 60 rpm for a short, steady period (the reduced "quick" protocol: G =
# 3.3 MPa, 0.25 s fill, 0.25 s settling, 1 s rotation), then
#   - Algorithm 1 over all 55 velocity intervals: I(t), h(t) per interval (layer.csv),
#     the per-interval summary with the regime fractions (sweep.csv),
#   - the quiver data of the last frame (quiver.csv),
#   - the Froude regime table for 1, 10 and 60 rpm (regime.txt),
#   - the drum instrument's CoI and dAoR against Table 1, and the averaged free surface,
#   - plots: layer.png (Fig. 13-like), quiver.png (Fig. 12-like), surface.png.
# Outputs go to ${OUT:-out}/. Each step writes its file atomically.
#
# Knobs (environment): OUT, ROTATE (s), and for the ctest smoke version FL (a built flowlayer:
# skips install and build), FILL_MASS (kg), SETTLE (s), FRAME_INTERVAL (s), KPI_FROM (s: `kpi drum
# --from`; default: kpi drum leaves out the start-up, doc/kpi.md).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -z "${FL:-}" ]; then
  ./scripts/install-deps.sh
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build build -j"$(nproc)" --target flowlayer
  FL=./build/tools/flowlayer
fi
fl=$FL
out=${OUT:-out}
rotate=${ROTATE:-1.0}
mkdir -p "$out"
skip=$(awk -v r="$rotate" 'BEGIN { printf "%.4g", 0.5 * r }')  # frames from the second half of the rotation
extra=()
[ -n "${FILL_MASS:-}" ] && extra+=(--fill-mass "$FILL_MASS")
[ -n "${SETTLE:-}" ] && extra+=(--settle "$SETTLE")

echo "== 1/6 simulate: drum at 60 rpm (quick protocol) =="
"$fl" simulate drum --protocol quick --rpm 60 --rotate "$rotate" --frame-interval "${FRAME_INTERVAL:-0.02}" \
  --skip-rotation "$skip" "${extra[@]}" --overwrite --out "$out/drum.h5"
echo "== 2/6 flowing layer, all 55 velocity intervals =="
"$fl" layer "$out/drum.h5" --intervals all --out "$out/layer.csv" --quiet
"$fl" sweep "$out/drum.h5" --intervals all --out "$out/sweep.csv" --quiet
"$fl" quiver "$out/drum.h5" --interval 0.1-1.0 --time 100 --out "$out/quiver.csv"
echo "== 3/6 drum regimes (Froude) =="
"$fl" regime --drum-diameter 0.084 --rpm 1,10,60 --dv 0.0018 --sphericity 0.85 | tee "$out/regime.txt"
"$fl" regime --drum-diameter 0.084 --rpm 1,10,60 --dv 0.0018 --sphericity 1.0 | tee -a "$out/regime.txt"
echo "== 4/6 drum KPIs against Table 1 =="
kpi_window=()
[ -n "${KPI_FROM:-}" ] && kpi_window+=(--from "$KPI_FROM")
"$fl" kpi drum "$out/drum.h5" "${kpi_window[@]}" --compare datasets/measured/table1_ledge_drum.toml \
  --profile-out "$out/surface.csv" --out "$out/kpi.csv" | tee "$out/kpi.txt"
echo "== 5/6 plots =="
"$fl" plot layer "$out/layer.csv" --intervals 0.1-1.0,0.3-0.7,0.5-0.9,0.8-1.0 --out "$out/layer.png"
"$fl" plot quiver "$out/quiver.csv" --out "$out/quiver.png"
"$fl" plot surface "$out/surface.csv" --out "$out/surface.png"
echo "== 6/6 done =="
echo "main job: outputs in $out/"
ls -l "$out"
