#!/usr/bin/env bash
# plan_bin_identical.sh: plans one scenario with two builds of `glidepath plan` (the cross build,
# run under its emulator, and the x86-64 host's) and passes only when both plan.bin files are
# byte-identical: no FMA contraction, fast-math or libm difference may change a plan. Then each
# build streams the plan through the core (`glidepath stream`): the hashes must be equal too.
#
#   plan_bin_identical.sh WORK_DIR SCENARIO.json HOST_GLIDEPATH -- TARGET_COMMAND...
# TARGET_COMMAND is the cross build's glidepath with its emulator in front (qemu-aarch64 -L ...).
# Exit: 0 identical; 1 different or a planner failed (its output is shown); 2 on bad usage.
set -uo pipefail

if [ $# -lt 5 ] || [ "$4" != -- ]; then
  echo "usage: plan_bin_identical.sh WORK_DIR SCENARIO.json HOST_GLIDEPATH -- TARGET_COMMAND..." >&2
  exit 2
fi
work="$1" scenario="$2" host="$3"
shift 4
name="plan_bin_identical: $(basename "$scenario")"
rm -rf "$work" && mkdir -p "$work" || exit 1

if ! "$@" plan "$scenario" -o "$work/target" >"$work/target.log" 2>&1; then
  cat "$work/target.log"
  echo "$name: the cross build's glidepath plan failed"
  exit 1
fi
if ! "$host" plan "$scenario" -o "$work/host" >"$work/host.log" 2>&1; then
  cat "$work/host.log"
  echo "$name: the host's glidepath plan ($host) failed"
  exit 1
fi
target_sum="$(cksum <"$work/target/plan.bin")" host_sum="$(cksum <"$work/host/plan.bin")"
echo "$name: cross build: plan.bin cksum $target_sum"
echo "$name: x86-64 host: plan.bin cksum $host_sum"
if ! cmp "$work/target/plan.bin" "$work/host/plan.bin"; then
  echo "$name: FAILED: the two plan.bin differ"
  exit 1
fi
echo "$name: ok: plan.bin byte-identical ($(wc -c <"$work/host/plan.bin") bytes)"

# stream_fnv1a64 of `glidepath stream DIR/plan.bin` (its summary.json).
stream_hash() {
  sed -nE 's/^  "stream_fnv1a64": "([0-9a-f]{16})",?$/\1/p' "$1/summary.json"
}
if ! "$@" stream "$work/target/plan.bin" -o "$work/target/stream" >>"$work/target.log" 2>&1 ||
   ! "$host" stream "$work/host/plan.bin" -o "$work/host/stream" >>"$work/host.log" 2>&1; then
  cat "$work/target.log" "$work/host.log"
  echo "$name: glidepath stream failed"
  exit 1
fi
target_hash="$(stream_hash "$work/target/stream")" host_hash="$(stream_hash "$work/host/stream")"
echo "$name: stream_fnv1a64: cross build $target_hash, x86-64 host $host_hash"
if [ -z "$host_hash" ] || [ "$target_hash" != "$host_hash" ]; then
  echo "$name: FAILED: the streams differ"
  exit 1
fi
echo "$name: ok: the same stream"
