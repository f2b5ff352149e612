#!/bin/sh
# Measures bench_playback against ozz-animation doing the same work, side by side: both programs
# pinned to one CPU and run in turn, round after round, so that each round compares the two in
# the same state of the machine. See README.md here.
#
#   tests/bench/ozz_reference/compare.sh OZZ_SOURCE_DIR [ROUNDS] [CPU]
#
# OZZ_SOURCE_DIR is an ozz-animation source tree (its include/ and src/); ROUNDS defaults to 8,
# CPU to 0. Run it from the top of the tree after `cmake --workflow --preset release`.
set -eu

if [ $# -lt 1 ]; then
  echo "usage: $0 OZZ_SOURCE_DIR [ROUNDS] [CPU]" >&2
  exit 2
fi
ozz=$1
rounds=${2:-8}
cpu=${3:-0}
ours=build/release/bin/bench_playback
out=build/ozz-reference
here=$(dirname "$0")

if ! command -v taskset >/dev/null; then
  echo "$0: taskset (util-linux) is needed to pin the benchmarks to one CPU" >&2
  exit 1
fi
if [ ! -x "$ours" ]; then
  echo "$0: $ours is missing: build the release preset first" >&2
  exit 1
fi
for f in include/ozz/animation/runtime/sampling_job.h src/animation/runtime/sampling_job.cc; do
  if [ ! -f "$ozz/$f" ]; then
    echo "$0: $ozz is not an ozz-animation source tree: $ozz/$f is missing" >&2
    exit 1
  fi
done

# ozz's runtime, the offline builders the benchmark uses, and the base they need. Unused
# serialisation code is left out of the link by the section flags.
mkdir -p "$out/obj"
flags="-O3 -DNDEBUG -std=c++17 -ffunction-sections -fdata-sections -I$ozz/include -I$ozz/src"
for source in base/memory/allocator.cc base/maths/simd_math.cc base/encode/group_varint.cc \
  animation/runtime/animation.cc animation/runtime/skeleton.cc \
  animation/runtime/sampling_job.cc animation/runtime/blending_job.cc \
  animation/runtime/local_to_model_job.cc animation/offline/raw_animation.cc \
  animation/offline/raw_animation_utils.cc animation/offline/raw_skeleton.cc \
  animation/offline/animation_builder.cc animation/offline/skeleton_builder.cc; do
  object="$out/obj/$(echo "$source" | tr / _).o"
  [ -f "$ozz/src/$source" ] || continue  # group_varint.cc is in recent versions only
  # shellcheck disable=SC2086
  g++ $flags -c "$ozz/src/$source" -o "$object"
done
# shellcheck disable=SC2086
g++ $flags -Wall -Wextra -Wno-ignored-attributes "$here/bench_ozz.cpp" "$out"/obj/*.o \
  -o "$out/bench_ozz" -Wl,--gc-sections -lbenchmark -lpthread

# One line per program and round: its name and the per_character figure of each benchmark.
raw="$out/rounds.txt"
: >"$raw"
i=0
while [ "$i" -lt "$rounds" ]; do
  for program in "$ours" "$out/bench_ozz"; do
    output=$(taskset -c "$cpu" "$program" --benchmark_min_time=0.3 2>&1)
    # A benchmark whose check of bone 20 fails reports no figure: stop rather than compare less.
    if echo "$output" | grep -q "ERROR OCCURRED"; then
      echo "$0: $(basename "$program") failed its check:" >&2
      echo "$output" | grep "ERROR OCCURRED" >&2
      exit 1
    fi
    echo "$output" |
      awk -v p="$(basename "$program")" '/per_character=/ {
        split($1, name, "/"); sub(/.*per_character=/, "", $NF); sub(/us$/, "", $NF);
        print p, name[1] "/" name[2], $NF }' >>"$raw"
  done
  i=$((i + 1))
done
for program in bench_playback bench_ozz; do
  if ! grep -q "^$program " "$raw"; then
    echo "$0: $program printed no per_character figure on CPU $cpu (is that CPU online?)" >&2
    exit 1
  fi
done

# Per round, ozz's time over ours (above 1: LIVE is faster), then over all rounds.
awk '
  $1 == "bench_playback" { split($2, n, "/"); ours[n[2], ++count[n[2]]] = $3; next }
  { split($2, n, "/"); key = $2; k = ++seen[key]; ratio[key, k] = $3 / ours[n[2], k];
    time[key, k] = $3; keys[key] = n[2] }
  END {
    for (key in keys) {
      min = 1e9; max = 0; sum = 0
      for (k = 1; k <= seen[key]; ++k) {
        r = ratio[key, k]; sum += r; if (r < min) min = r; if (r > max) max = r
      }
      printf "%-40s ozz / LIVE per round: min %.2f, mean %.2f, max %.2f (%d rounds)\n",
        key, min, sum / seen[key], max, seen[key]
    }
  }' "$raw" | sort
echo "(each round's figures, us per character-frame: $raw)"
