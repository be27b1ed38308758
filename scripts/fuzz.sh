#!/usr/bin/env bash
# Run the libFuzzer harnesses of a FLOWLAYER_FUZZ build (doc/reliability.md).
#   scripts/fuzz.sh BUILD_DIR [RUNS] [MAX_SECONDS] [HARNESS...]
# FUZZ_FLAGS adds libFuzzer flags, e.g. "-fork=1 -ignore_crashes=1 -ignore_timeouts=1" to go on
# past findings (counted in the log) where a library's own defects are found at once.
# Each harness starts from a corpus seeded with the test data files of its format
# (BUILD_DIR/fuzz-corpus/NAME), writes crashing inputs to BUILD_DIR/fuzz-artifacts/NAME/ and
# its log to BUILD_DIR/fuzz-NAME.log, and stops after RUNS executions (default 1000000) or
# MAX_SECONDS (default 600), whichever comes first, on inputs of at most the harness's max_len
# bytes. Exit status: non-zero if a harness crashed.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: scripts/fuzz.sh BUILD_DIR [RUNS] [MAX_SECONDS] [HARNESS...]}
runs=${2:-1000000}
seconds=${3:-600}
shift $(( $# < 3 ? $# : 3 ))
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(fuzz_liggghts fuzz_dump_gz fuzz_edem fuzz_setup fuzz_campaign fuzz_measured \
                                           fuzz_runfile fuzz_checkpoint fuzz_plot)

seeds() {
  case "$1" in
    fuzz_liggghts) ls tests/io/data/*.liggghts tests/io/data/*.lammps tests/io/data/bad/dump_* tests/tools/data/*.liggghts \
                      tests/tools/data/bad/*.liggghts ;;
    fuzz_edem) ls tests/io/data/*.csv tests/io/data/bad/edem_* tests/tools/data/*.csv tests/tools/data/bad/*.csv ;;
    fuzz_setup) ls datasets/setups/*.toml tests/sim/data/*.toml tests/diagnose/data/*.toml ;;
    fuzz_campaign) ls datasets/campaigns/*.toml tests/tools/data/*.toml ;;
    fuzz_measured) ls datasets/measured/*.toml ;;
    fuzz_dump_gz) ls fuzz/seeds/dump_gz/*.gz tests/io/data/*.liggghts tests/io/data/*.lammps tests/io/data/bad/dump_* ;;
    fuzz_runfile) ls tests/io/data/hdf5/run_*.h5 ;;
    fuzz_checkpoint) ls tests/io/data/hdf5/*.ckpt tests/io/data/hdf5/bed.h5 ;;
    fuzz_plot) ls fuzz/seeds/plot/*.csv ;;
    *) echo "unknown harness $1" >&2; return 1 ;;
  esac
}

# The byte a harness whose first byte chooses a mode reads before the seed (two hex digits; none
# for the others): fuzz_dump_gz compresses inputs whose first byte is odd and reads the others as
# they are; fuzz_plot's first byte is the verb (0 layer, 1 quiver, 2 surface, 3 heap).
mode_byte() {
  case "$1:$(basename "$2")" in
    fuzz_dump_gz:*.gz) echo 00 ;;
    fuzz_dump_gz:*) echo 01 ;;
    fuzz_plot:layer*) echo 00 ;;
    fuzz_plot:quiver*) echo 01 ;;
    fuzz_plot:surface*) echo 02 ;;
    fuzz_plot:heap*) echo 03 ;;
  esac
}

# The largest input: the seeds' sizes with room to grow (HDF5 seeds are 40-75 kB).
max_len() {
  case "$1" in
    fuzz_runfile | fuzz_checkpoint) echo 81920 ;;
    fuzz_setup | fuzz_campaign | fuzz_measured) echo 8192 ;;
    *) echo 2048 ;;
  esac
}

# Leaks inside HDF5 that no caller can free (fuzz/lsan.supp).
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"

# The HDF5 harnesses: HDF5 1.10.8 leaks on more of its error paths than a suppression list can
# name, so leak checking is off there (the io tests under ASan check the readers' own frees); and
# HDF5 checks malloc's result, so an absurd size it asks for returns null instead of stopping ASan.
harness_flags() {
  case "$1" in
    fuzz_runfile | fuzz_checkpoint) echo "-detect_leaks=0" ;;
  esac
}
harness_asan() {
  case "$1" in
    fuzz_runfile | fuzz_checkpoint) echo "allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}" ;;
    *) echo "${ASAN_OPTIONS:-}" ;;
  esac
}

status=0
for h in "${harnesses[@]}"; do
  corpus="$build/fuzz-corpus/$h"
  artifacts="$build/fuzz-artifacts/$h"
  mkdir -p "$corpus" "$artifacts"
  seeds "$h" | while read -r f; do
    seed="$corpus/seed-$(basename "$f")"
    [ -e "$seed" ] && continue
    byte=$(mode_byte "$h" "$f")
    if [ -n "$byte" ]; then { printf "\\x$byte"; cat "$f"; } >"$seed"; else cp "$f" "$seed"; fi
  done
  echo "== $h: up to $runs executions or $seconds s" >&2
  # shellcheck disable=SC2046
  if ! ASAN_OPTIONS=$(harness_asan "$h") "$build/fuzz/$h" $(harness_flags "$h") ${FUZZ_FLAGS:-} -runs="$runs" -max_total_time="$seconds" -max_len="$(max_len "$h")" -timeout=10 -print_final_stats=1 \
      -artifact_prefix="$artifacts/" "$corpus" >"$build/fuzz-$h.log" 2>&1; then
    echo "$h: crashed, see $build/fuzz-$h.log and $artifacts/" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$build/fuzz-$h.log" >&2 || true
done
exit $status
