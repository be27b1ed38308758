#!/usr/bin/env bash
# The main job on built-in defaults: fill the paper's rotating drum, rotate it at 60 rpm for a
# short steady period (reduced "quick" protocol), then analyse the flowing layer and classify
# the drum regimes. Outputs go to ${OUT:-out/}.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" --target flowlayer
out=${OUT:-out}
mkdir -p "$out"
fl=./build/tools/flowlayer
"$fl" simulate drum --protocol quick --rpm 60 --frame-interval 0.02 --frames-from 0.9 --out "$out/drum.h5"
echo
echo "main job: outputs in $out/"
ls -l "$out"
