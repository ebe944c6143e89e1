#!/usr/bin/env bash
# toolchain/callgrind_tick.sh: instructions per axis-tick of Interpolator::Tick(), counted by callgrind.
#   toolchain/callgrind_tick.sh [BUILD_DIR] [TICKS]     (defaults: build/release, 200000)
# Needs interpolator_bench built in BUILD_DIR. Runs its --probe mode (TICKS ticks of chained
# 256-tick segments, nothing else of note) and counts only inside the out-of-line TickOnce(),
# i.e. Tick() plus one call, segment starts included.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build/release}"
ticks="${2:-200000}"
bench="$build/tests/bench/interpolator_bench"
[ -x "$bench" ] || { echo "callgrind_tick: build interpolator_bench first ($bench)" >&2; exit 1; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for axes in 1 3 6 8; do
  valgrind --tool=callgrind --callgrind-out-file="$work/out" --toggle-collect='*TickOnce*' \
    "$bench" --probe "$axes" "$ticks" >/dev/null 2>"$work/log"
  ir="$(awk '/^summary:/ {print $2}' "$work/out")"
  awk -v ir="$ir" -v t="$ticks" -v a="$axes" \
    'BEGIN { printf "%d axes: %6.1f instructions per tick, %5.2f per axis-tick\n", a, ir / t, ir / t / a }'
done
