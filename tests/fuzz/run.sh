#!/usr/bin/env bash
# tests/fuzz/run.sh [SECONDS] [TARGET...]: build the libFuzzer targets (the `fuzz` preset: clang 14,
# ASan + UBSan) and run each for SECONDS (default 30), GLIDEPATH_JOBS of them at once (default: the
# number of cores). Fails on any crash, sanitizer report, leak, uncaught exception, timeout (an
# input slower than GLIDEPATH_FUZZ_TIMEOUT seconds, default 10) or out-of-memory. Findings land in
# build/fuzz/fuzz-work/TARGET/artifacts/; reproduce one with `build/fuzz/tests/fuzz/TARGET_fuzz
# FILE`, then save it, minimized, under tests/fuzz/regressions/TARGET/ so that every build replays
# it.
#   tests/fuzz/run.sh            every target, 30 s each (what CI runs)
#   tests/fuzz/run.sh 3600 plan  one target for an hour
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"

seconds="${1:-30}"
[ $# -gt 0 ] && shift
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
  echo "run.sh: SECONDS must be a positive integer, not '$seconds'" >&2
  exit 2
fi
all_targets=(scenario plan modbus_map gpio_map modbus_reply)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")
timeout_s="${GLIDEPATH_FUZZ_TIMEOUT:-10}"
jobs="${GLIDEPATH_JOBS:-$(nproc)}"

if [ ! -f build/fuzz/build.ninja ]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake --preset fuzz "${launcher[@]}" >/dev/null
fi
cmake --build --preset fuzz -j "$jobs" --target "${targets[@]/%/_fuzz}"

# fuzz_one TARGET: runs one target for $seconds into its work folder (last.log, artifacts/).
fuzz_one() {
  local target="$1" work="build/fuzz/fuzz-work/$1"
  mkdir -p "$work/corpus" "$work/artifacts"
  local options=(-max_total_time="$seconds" -timeout="$timeout_s" -rss_limit_mb=2048
                 -artifact_prefix="$work/artifacts/" -print_final_stats=1)
  [ -f "tests/fuzz/$target.dict" ] && options+=(-dict="tests/fuzz/$target.dict")
  # The work corpus (first folder) grows in the build tree; the seeds in the source tree stay as
  # they are. Saved regressions are seeds too.
  local seeds=("tests/fuzz/corpus/$target")
  [ -d "tests/fuzz/regressions/$target" ] && seeds+=("tests/fuzz/regressions/$target")
  local status=0
  "build/fuzz/tests/fuzz/${target}_fuzz" "${options[@]}" "$work/corpus" "${seeds[@]}" >"$work/last.log" 2>&1 || status=$?
  echo "$status" >"$work/status"
}

# Each libFuzzer process uses one core: run up to $jobs of them at a time.
printf '\n======== fuzz: %s targets, %s s each, %s at a time ========\n' "${#targets[@]}" "$seconds" "$jobs"
running=0
for target in "${targets[@]}"; do
  rm -f "build/fuzz/fuzz-work/$target/status"
  fuzz_one "$target" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true

failed=0
results=()
for target in "${targets[@]}"; do
  work="build/fuzz/fuzz-work/$target"
  log="$work/last.log"
  status="$(cat "$work/status" 2>/dev/null || echo 1)"
  printf '\n======== fuzz %s: %s s ========\n' "$target" "$seconds"
  tail -n 25 "$log" 2>/dev/null || true
  runs="$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' "$log" | tail -1)"
  rate="$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+)/\1/p' "$log" | tail -1)"
  cov="$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | cut -d' ' -f2)"
  if [ "$status" -eq 0 ] && ! grep -qE 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer)|runtime error:|fuzz finding:' "$log"; then
    verdict=ok
  else
    verdict=FAILED
    failed=$((failed + 1))
  fi
  results+=("$(printf '  %-12s %-7s %6s s %10s runs %7s exec/s  cov %s' "$target" "$verdict" "$seconds" "${runs:-?}" "${rate:-?}" "${cov:-?}")")
done

printf '\n======== fuzz summary ========\n'
printf '%s\n' "${results[@]}"
if [ "$failed" -ne 0 ]; then
  echo "run.sh: $failed of ${#targets[@]} targets found a problem; see build/fuzz/fuzz-work/*/last.log and artifacts/" >&2
  exit 1
fi
