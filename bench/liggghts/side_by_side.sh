#!/usr/bin/env bash
# flowlayer vs LIGGGHTS 3.8 on the paper's drum, one after the other in one run.
#
#   apt-get install -y liggghts          # the Debian package (binary `liggghts`, Open MPI)
#   cmake -S . -B build && cmake --build build -j2 --target bench_drum_side
#   bench/liggghts/side_by_side.sh [BUILD_DIR]
#
# Environment: STEPS (timed block, default 2000), WARMUP (200), PHYS_TIME (simulated seconds of
# the physics check, default 0.6; 0 skips it), AVG_FROM (average the free surface from this
# time on, default 0.3), FRAME_EVERY (0.01 s), PHYS_NP (threads/ranks of the physics check, 2),
# REPS (rounds of the timings, default 1; medians reported), CEILING (1: also time two
# 1-thread flowlayer runs at once, the most two cores of this host give this work without any
# sharing between threads; 0 skips it; default 1), WORK (scratch folder, default
# BUILD_DIR/side_by_side), OMP_WAIT_POLICY (default: libgomp's own on an idle machine, passive
# when the load average is above 0.5 at the start).
#
# What is the same in both: the settled bed (bench_drum_side bed writes one state as a
# LIGGGHTS dump, read by flowlayer, and as a read_data file, read by LIGGGHTS), the drum
# (84 mm x 20 mm, drum wall + end plates turning at 60 rpm from rest), G = 33 MPa, the time
# step (60 % of the Rayleigh step of the smallest particle), the neighbour skin (0.25 d_min,
# rebuild when a particle moved more than skin/2), and the contact law (Hertz + tangential
# history + rolling epsd2; flowlayer in its LIGGGHTS-parity configuration). Differences that
# remain are listed in doc/performance.md.
set -euo pipefail
REPS=${REPS:-1}        # rounds of the timings (medians are reported; 3 on a noisy host)
CEILING=${CEILING:-1}  # also time two 1-thread runs at once (the host's 2-core ceiling)
[[ $CEILING == 0 || $CEILING == 1 ]] || { echo "side_by_side: CEILING='$CEILING': must be 0 or 1" >&2; exit 2; }
[[ $REPS =~ ^[1-9][0-9]*$ ]] || { echo "side_by_side: REPS='$REPS': must be a whole number >= 1" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
bin=$(cd "$build" && pwd)/bench/bench_drum_side
[[ -x $bin ]] || { echo "side_by_side: $bin not found; build the target bench_drum_side" >&2; exit 2; }
command -v liggghts >/dev/null || { echo "side_by_side: liggghts not found (apt-get install -y liggghts)" >&2; exit 2; }
STEPS=${STEPS:-2000}
WARMUP=${WARMUP:-200}
PHYS_TIME=${PHYS_TIME:-0.6}
AVG_FROM=${AVG_FROM:-0.3}
FRAME_EVERY=${FRAME_EVERY:-0.01}
PHYS_NP=${PHYS_NP:-2}  # threads / ranks of the physics check (1 on a loaded machine)
work=${WORK:-$(cd "$build" && pwd)/side_by_side}
mkdir -p "$work"
cd "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
# On a shared 2-core machine waiting threads / ranks must sleep instead of spinning: a spinning
# waiter steals the core its partner needs (measured: 6x slower OpenMP steps at load 8). On an
# idle machine libgomp's default (spin a while, then sleep) is faster: 2 threads 0.99-1.20e7 vs
# 0.89-1.10e7 particle-steps/s with passive, 3 interleaved rounds (doc/performance.md, 1.7).
if [[ -z ${OMP_WAIT_POLICY:-} ]] && awk -v l="$(cut -d' ' -f1 /proc/loadavg)" 'BEGIN { exit !(l > 0.5) }'; then
  export OMP_WAIT_POLICY=passive
fi
echo "== OpenMP wait policy: ${OMP_WAIT_POLICY:-libgomp default} (load $(cut -d' ' -f1 /proc/loadavg))"
export OMPI_MCA_mpi_yield_when_idle=${OMPI_MCA_mpi_yield_when_idle:-1}
# BED=DIR: use DIR/bed.dump + DIR/bed.data (e.g. a bed already flowing, from run --save).
if [[ -n ${BED:-} ]]; then cp "$BED/bed.dump" "$BED/bed.data" "$work/"; fi

if [[ ! -s bed.dump || ! -s bed.data ]]; then
  echo "== making the settled bed (once; cached in $work)"
  "$bin" bed --out "$work" --threads 2
fi
read -r dt skin < <("$bin" params)

# STL meshes: the drum wall (R = 42 mm, 144 facets around, y in [-10, 10] mm) and the two end
# plates (triangle fans, radius 1.001 R so they close the drum).
awk -v R=0.042 -v hw=0.010 -v n=144 'BEGIN {
  pi = atan2(0, -1); print "solid drum"
  for (k = 0; k < n; ++k) {
    a0 = 2 * pi * k / n; a1 = 2 * pi * (k + 1) / n
    x0 = R * cos(a0); z0 = R * sin(a0); x1 = R * cos(a1); z1 = R * sin(a1)
    am = 0.5 * (a0 + a1); nx = -cos(am); nz = -sin(am)
    printf "facet normal %.9g 0 %.9g\n outer loop\n  vertex %.12g %.12g %.12g\n  vertex %.12g %.12g %.12g\n  vertex %.12g %.12g %.12g\n endloop\nendfacet\n", nx, nz, x0, -hw, z0, x1, -hw, z1, x1, hw, z1
    printf "facet normal %.9g 0 %.9g\n outer loop\n  vertex %.12g %.12g %.12g\n  vertex %.12g %.12g %.12g\n  vertex %.12g %.12g %.12g\n endloop\nendfacet\n", nx, nz, x0, -hw, z0, x1, hw, z1, x0, hw, z0
  }
  print "endsolid drum" }' > drum.stl
for side in front back; do
  awk -v R=0.042042 -v y=$([[ $side == front ]] && echo -0.010 || echo 0.010) -v n=144 -v name=$side 'BEGIN {
    pi = atan2(0, -1); print "solid " name
    ny = (y < 0) ? 1 : -1
    for (k = 0; k < n; ++k) {
      a0 = 2 * pi * k / n; a1 = 2 * pi * (k + 1) / n
      printf "facet normal 0 %d 0\n outer loop\n  vertex 0 %.12g 0\n  vertex %.12g %.12g %.12g\n  vertex %.12g %.12g %.12g\n endloop\nendfacet\n", ny, y, R * cos(a0), y, R * sin(a0), R * cos(a1), y, R * sin(a1)
    }
    print "endsolid " name }' > $side.stl
done

lig_time() {  # ranks -> prints particle-steps/s of the timed block
  local np=$1 log=lig_time_np$1.log
  local cmd=(liggghts -echo none -screen "$log.screen" -log "$log" -in "$here/in.drum_side" -var bed bed.data -var dt "$dt"
             -var skin "$skin" -var warmup "$WARMUP" -var steps "$STEPS" -var mode 0)
  if [[ $np -gt 1 ]]; then mpirun -np "$np" "${cmd[@]}" >/dev/null; else "${cmd[@]}" >/dev/null; fi
  # Last "Loop time of T on P procs for N steps with M atoms" = the timed block.
  grep "^Loop time of" "$log" | tail -1 | awk '{ printf "%.6g %s\n", $12 * $9 / $4, $4 }'
}
fl_time() {  # threads -> particle-steps/s
  "$bin" run --bed bed.dump --steps "$STEPS" --warmup "$WARMUP" --threads "$1" | tee "fl_time_t$1.log" >&2
  sed -n 's/.* s wall, \([0-9.e+]*\) particle-steps\/s.*/\1/p' "fl_time_t$1.log" | head -1
}

fl_pair() {  # two 1-thread runs at the same time -> the sum of their particle-steps/s
  # Both time the same block while the other runs (they start together; the one that ends first
  # leaves the other a short tail alone, so the sum is at most slightly high). No data, cache
  # line or barrier is shared between them: what two threads could reach at best on this host.
  "$bin" run --bed bed.dump --steps "$STEPS" --warmup "$WARMUP" --threads 1 > fl_pair_a.log &
  local other=$!
  "$bin" run --bed bed.dump --steps "$STEPS" --warmup "$WARMUP" --threads 1 > fl_pair_b.log
  wait "$other"
  cat fl_pair_a.log fl_pair_b.log | sed -n 's/.* s wall, \([0-9.e+]*\) particle-steps\/s.*/\1/p' |
    awk '{ s += $1; n++ } END { if (n == 2) printf "%.6g\n", s; else exit 1 }'
}

echo "== timing $STEPS steps after $WARMUP warm-up steps (dt = $dt s, skin = $skin m), one code after the other, $REPS round(s)"
# Each round runs the timings in turn (flowlayer 1, LIGGGHTS 1, flowlayer 2, LIGGGHTS 2, and with
# CEILING two flowlayer 1-thread runs at once), so a drift of the host's speed hits both codes
# alike within a round; the table gives each round and the medians over the rounds.
fl1s=() lig1s=() fl2s=() lig2s=() pairs=()
for ((round = 1; round <= REPS; ++round)); do
  fl1s+=("$(fl_time 1)")
  read -r lig lig_wall < <(lig_time 1)
  lig1s+=("$lig")
  echo "LIGGGHTS 1 rank: ${lig_wall} s, $lig particle-steps/s" >&2
  fl2s+=("$(fl_time 2)")
  read -r lig lig_wall < <(lig_time 2)
  lig2s+=("$lig")
  echo "LIGGGHTS 2 ranks: ${lig_wall} s, $lig particle-steps/s" >&2
  if ((CEILING)); then
    pairs+=("$(fl_pair)")
    echo "flowlayer, two 1-thread runs at once: ${pairs[-1]} particle-steps/s in all" >&2
  fi
done
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : 0.5 * (v[NR / 2] + v[NR / 2 + 1]) }'; }
fl1=$(median "${fl1s[@]}") lig1=$(median "${lig1s[@]}") fl2=$(median "${fl2s[@]}") lig2=$(median "${lig2s[@]}")
pair=0
if ((CEILING)); then pair=$(median "${pairs[@]}"); fi

if awk -v t="$PHYS_TIME" 'BEGIN { exit !(t > 0) }'; then
  echo "== physics check: ${PHYS_TIME} s at 60 rpm from rest, free surface averaged from t = $AVG_FROM s every $FRAME_EVERY s ($PHYS_NP threads / ranks)"
  fl_angle=$("$bin" run --bed bed.dump --steps 0 --warmup 0 --threads "$PHYS_NP" --physics-time "$PHYS_TIME" \
               --average-from "$AVG_FROM" --frame-every "$FRAME_EVERY" | tee fl_phys.log | sed -n 's/.*dynamic angle \([0-9.]*\) deg.*/\1/p')
  cat fl_phys.log | grep physics >&2
  read -r avgsteps dumpevery dumpsteps < <(awk -v a="$AVG_FROM" -v e="$FRAME_EVERY" -v t="$PHYS_TIME" -v dt="$dt" \
    'BEGIN { s = int(a / dt + 0.5); d = int(e / dt + 0.5); n = int(t / dt + 0.5) - s; print s, d, n }')
  rm -f lig_phys.dump
  mpirun -np "$PHYS_NP" liggghts -echo none -screen lig_phys.screen -log lig_phys.log -in "$here/in.drum_side" -var bed bed.data \
    -var dt "$dt" -var skin "$skin" -var warmup 0 -var steps 0 -var mode 1 -var avgsteps "$avgsteps" \
    -var dumpevery "$dumpevery" -var dumpsteps "$dumpsteps" -var dumpfile lig_phys.dump >/dev/null
  lig_angle=$("$bin" angle --dump lig_phys.dump --timestep "$dt" --average-from "$AVG_FROM" | tee lig_angle.log |
              sed -n 's/.*dynamic angle \([0-9.]*\) deg.*/\1/p')
  cat lig_angle.log >&2
fi

echo "== result ($(date -u +%Y-%m-%dT%H:%M:%SZ), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
if ((REPS > 1)); then
  for ((k = 0; k < REPS; ++k)); do
    awk -v r=$((k + 1)) -v f1="${fl1s[k]}" -v l1="${lig1s[k]}" -v f2="${fl2s[k]}" -v l2="${lig2s[k]}" \
        -v p="${pairs[k]:-0}" 'BEGIN {
      printf "round %d: 1 thread %.4g vs %.4g (%.2f), 2 threads %.4g vs %.4g (%.2f), our 2-vs-1 %.2f", r, f1, l1, f1 / l1, f2, l2, f2 / l2, f2 / f1
      if (p > 0) printf ", two 1-thread runs at once %.4g (host ceiling %.2f)", p, p / f1
      printf "\n" }'
  done
  echo "medians over $REPS rounds:"
fi
awk -v f1="$fl1" -v l1="$lig1" -v f2="$fl2" -v l2="$lig2" 'BEGIN {
  printf "%-28s %14s %14s %8s\n", "", "flowlayer", "LIGGGHTS", "ratio"
  printf "%-28s %14.4g %14.4g %8.2f\n", "1 thread / 1 rank  [ps/s]", f1, l1, f1 / l1
  printf "%-28s %14.4g %14.4g %8.2f\n", "2 threads / 2 ranks [ps/s]", f2, l2, f2 / l2
  printf "%-28s %14.2f %14.2f\n", "2-vs-1 scaling", f2 / f1, l2 / l1 }'
if ((CEILING)); then
  awk -v f1="$fl1" -v f2="$fl2" -v p="$pair" 'BEGIN {
    printf "%-28s %14.4g %14s  (host ceiling 2-vs-1 %.2f; our 2 threads reach %.0f %% of it)\n", "two 1-thread runs [ps/s]", p, "", p / f1, 100 * f2 / p }'
fi
if [[ -n ${fl_angle:-} ]]; then
  awk -v a="$fl_angle" -v b="$lig_angle" 'BEGIN { d = a - b; if (d < 0) d = -d
    printf "%-28s %14.2f %14.2f %8s  (|diff| = %.2f deg, %s)\n", "dynamic angle [deg]", a, b, "", d, d <= 1 ? "agree within 1 deg" : "DIFFER by more than 1 deg" }'
fi
