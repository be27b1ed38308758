#!/usr/bin/env bash
# Run the libFuzzer harnesses of a FLOWLAYER_FUZZ build (doc/reliability.md).
#   scripts/fuzz.sh BUILD_DIR [RUNS] [MAX_SECONDS] [HARNESS...]
# Each harness starts from a corpus seeded with the test data files of its format
# (BUILD_DIR/fuzz-corpus/NAME), writes crashing inputs to BUILD_DIR/fuzz-artifacts/NAME/ and
# its log to BUILD_DIR/fuzz-NAME.log, and stops after RUNS executions (default 1000000) or
# MAX_SECONDS (default 600), whichever comes first. Exit status: non-zero if a harness crashed.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: scripts/fuzz.sh BUILD_DIR [RUNS] [MAX_SECONDS] [HARNESS...]}
runs=${2:-1000000}
seconds=${3:-600}
shift $(( $# < 3 ? $# : 3 ))
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(fuzz_liggghts fuzz_edem fuzz_setup fuzz_campaign fuzz_measured)

seeds() {
  case "$1" in
    fuzz_liggghts) ls tests/io/data/*.liggghts tests/io/data/*.lammps tests/io/data/bad/dump_* tests/tools/data/*.liggghts \
                      tests/tools/data/bad/*.liggghts ;;
    fuzz_edem) ls tests/io/data/*.csv tests/io/data/bad/edem_* tests/tools/data/*.csv tests/tools/data/bad/*.csv ;;
    fuzz_setup) ls datasets/setups/*.toml tests/sim/data/*.toml tests/diagnose/data/*.toml ;;
    fuzz_campaign) ls datasets/campaigns/*.toml tests/tools/data/*.toml ;;
    fuzz_measured) ls datasets/measured/*.toml ;;
    *) echo "unknown harness $1" >&2; return 1 ;;
  esac
}

status=0
for h in "${harnesses[@]}"; do
  corpus="$build/fuzz-corpus/$h"
  artifacts="$build/fuzz-artifacts/$h"
  mkdir -p "$corpus" "$artifacts"
  seeds "$h" | while read -r f; do cp -n "$f" "$corpus/seed-$(basename "$f")"; done
  echo "== $h: up to $runs executions or $seconds s" >&2
  if ! "$build/fuzz/$h" -runs="$runs" -max_total_time="$seconds" -timeout=10 -print_final_stats=1 \
      -artifact_prefix="$artifacts/" "$corpus" >"$build/fuzz-$h.log" 2>&1; then
    echo "$h: crashed, see $build/fuzz-$h.log and $artifacts/" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$build/fuzz-$h.log" >&2 || true
done
exit $status
