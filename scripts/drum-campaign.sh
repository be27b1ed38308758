#!/usr/bin/env bash
# Repetitions of the rotating drum at several speeds, the way the paper's Tables 1 and 11 are
# made: per seed one particle bed (fill + settle) is generated once and reused at every speed;
# then, per speed, the instrument KPIs (CoI, dAoR) as mean ± 95 % CI (Student t) over the
# seeds, compared with Table 1. Resumable: finished files are kept, an interrupted rotation
# run continues from its checkpoint (run it again with the same settings).
#
# Usage: scripts/drum-campaign.sh [OUT_DIR]           (default: campaign/)
# Knobs (environment):
#   FL              a built flowlayer (default ./build/tools/flowlayer)
#   SEEDS           "1 2 3"       factory seeds = repetitions
#   RPMS            "1 10 60"     drum speeds
#   PROTOCOL        quick         simulate drum --protocol (quick or paper)
#   ROTATE          20            rotation time [s] (Table 7: 20)
#   SKIP            ROTATE/4      rotation time before frames are used [s] (the bed reaches its regime)
#   FRAME_INTERVAL  0.1           [s] between frames (the KPIs use every frame of a run)
#   FILL            ""            options for the bed runs, e.g. "--fill-rate 0.11 --settle 0.25"
#   EXTRA           ""            options for every run, e.g. "--shear-modulus 0.33e6 --mu-s 0.6"
#   THREADS         0             OpenMP threads per run (0 = all cores)
#   KPI_FROM        ""            [s] kpi drum --from (default: kpi drum leaves out the start-up, doc/kpi.md)
set -euo pipefail
cd "$(dirname "$0")/.."
fl=${FL:-./build/tools/flowlayer}
out=${1:-campaign}
seeds=${SEEDS:-1 2 3}
rpms=${RPMS:-1 10 60}
protocol=${PROTOCOL:-quick}
rotate=${ROTATE:-20}
skip=${SKIP:-$(awk -v r="$rotate" 'BEGIN { printf "%.6g", 0.25 * r }')}
frame_interval=${FRAME_INTERVAL:-0.1}
threads=${THREADS:-0}
read -r -a fill <<< "${FILL:-}"
read -r -a extra <<< "${EXTRA:-}"
kpi_window=()
[ -n "${KPI_FROM:-}" ] && kpi_window+=(--from "$KPI_FROM")
[ -x "$fl" ] || { echo "drum-campaign: $fl is not an executable flowlayer (set FL)" >&2; exit 2; }
mkdir -p "$out"
summary="$out/campaign.txt"
{
  echo "# drum campaign $(date -u +%FT%TZ): protocol $protocol, seeds [$seeds], rpm [$rpms], rotate $rotate s,"
  echo "# frames from $skip s after the rotation start every $frame_interval s; fill: ${FILL:-default}; extra: ${EXTRA:-none}"
} > "$summary.partial"

for seed in $seeds; do
  bed="$out/bed_s$seed.h5"
  if [ ! -f "$bed" ]; then
    echo "== bed, seed $seed =="
    "$fl" simulate drum --protocol "$protocol" --seed "$seed" --rotate 0 --threads "$threads" "${fill[@]}" \
      "${extra[@]}" --overwrite --save-bed "$bed" --out "$out/fill_s$seed.h5"
  fi
  for rpm in $rpms; do
    run="$out/run_s${seed}_${rpm}rpm.h5"
    [ -f "$run" ] && continue
    echo "== seed $seed, $rpm rpm =="
    if [ -f "$run.ckpt" ]; then
      "$fl" simulate drum --out "$run" --resume --threads "$threads"
    else
      "$fl" simulate drum --protocol "$protocol" --bed "$bed" --rpm "$rpm" --rotate "$rotate" \
        --skip-rotation "$skip" --frame-interval "$frame_interval" --threads "$threads" "${extra[@]}" --out "$run"
    fi
  done
done

for rpm in $rpms; do
  files=()
  for seed in $seeds; do files+=("$out/run_s${seed}_${rpm}rpm.h5"); done
  echo "== KPIs at $rpm rpm over seeds [$seeds] ==" | tee -a "$summary.partial"
  "$fl" kpi drum "${files[@]}" "${kpi_window[@]}" --compare datasets/measured/table1_ledge_drum.toml --out "$out/kpi_${rpm}rpm.csv" \
    | tee -a "$summary.partial"
done
mv "$summary.partial" "$summary"
echo "drum-campaign: summary in $summary"
