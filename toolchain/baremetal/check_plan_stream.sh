#!/usr/bin/env bash
# check_plan_stream.sh: runs a plan_firmware image under QEMU and compares the tick count and
# stream_fnv1a64 it prints with those of a `glidepath sim` summary.json for the same scenario.
#
#   check_plan_stream.sh [--expect-mismatch] [--longer-than-flash PLAN.bin SIZE_TOOL]
#                        QEMU MACHINE IMAGE.elf SUMMARY.json [qemu args...]
# Exit: 0 when the image ran to its end (exit 0, "plan_firmware: done") and both figures equal
# the summary's; with --expect-mismatch, 0 only when it ran to its end and the hash differs (the
# negative test: a plan changed by one count must be caught); with --longer-than-flash, also only
# when PLAN.bin is larger than the image's flash (text + data, by SIZE_TOOL, arm-none-eabi-size).
# 1 otherwise; 2 on bad usage.
set -uo pipefail

expect_mismatch=0
longer_plan="" size_tool=""
while [ $# -gt 0 ]; do
  case "$1" in
    --expect-mismatch) expect_mismatch=1; shift ;;
    --longer-than-flash)
      if [ $# -lt 3 ]; then echo "check_plan_stream.sh: --longer-than-flash needs PLAN.bin SIZE_TOOL" >&2; exit 2; fi
      longer_plan="$2" size_tool="$3"
      shift 3 ;;
    *) break ;;
  esac
done
if [ $# -lt 4 ]; then
  echo "usage: check_plan_stream.sh [--expect-mismatch] QEMU MACHINE IMAGE.elf SUMMARY.json [qemu args...]" >&2
  exit 2
fi
qemu="$1" machine="$2" image="$3" summary="$4"
shift 4
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
name="check_plan_stream: $(basename "$image") on $machine"

if [ ! -f "$summary" ]; then
  echo "$name: no summary: $summary"
  exit 1
fi
# summary.json (nlohmann, indent 2): the top-level fields sit at two spaces.
want_ticks="$(sed -nE 's/^  "ticks": ([0-9]+),?$/\1/p' "$summary")"
want_hash="$(sed -nE 's/^  "stream_fnv1a64": "([0-9a-f]{16})",?$/\1/p' "$summary")"
if [ -z "$want_ticks" ] || [ -z "$want_hash" ]; then
  echo "$name: $summary has no top-level ticks or stream_fnv1a64"
  exit 1
fi

if [ -n "$longer_plan" ]; then
  plan_bytes="$(stat -c %s "$longer_plan" 2>/dev/null)"
  flash_bytes="$("$size_tool" -B "$image" 2>/dev/null | awk 'NR == 2 { print $1 + $2 }')"
  if [ -z "$plan_bytes" ] || [ -z "$flash_bytes" ]; then
    echo "$name: cannot measure $longer_plan or the image's flash"
    exit 1
  fi
  echo "$name: plan $plan_bytes bytes, the image's flash $flash_bytes bytes"
  if [ "$plan_bytes" -le "$flash_bytes" ]; then
    echo "$name: FAILED: the plan is not longer than the image's flash"
    exit 1
  fi
fi

output="$("$here/run_qemu.sh" "$qemu" "$machine" "$image" '^plan_firmware: done$' 60 "$@")"
status=$?
printf '%s\n' "$output"
if [ $status -ne 0 ]; then
  echo "$name: the image did not run to its end"
  exit 1
fi
got_ticks="$(sed -nE 's/^plan_firmware: ticks ([0-9]+)$/\1/p' <<<"$output")"
got_hash="$(sed -nE 's/^plan_firmware: stream_fnv1a64 0x([0-9a-f]{16})$/\1/p' <<<"$output")"
if [ -z "$got_ticks" ] || [ -z "$got_hash" ]; then
  echo "$name: the image printed no tick count or hash"
  exit 1
fi

echo "$name: image:          ticks $got_ticks, stream_fnv1a64 $got_hash"
echo "$name: glidepath sim:  ticks $want_ticks, stream_fnv1a64 $want_hash ($summary)"
if [ "$got_ticks" = "$want_ticks" ] && [ "$got_hash" = "$want_hash" ]; then
  if [ $expect_mismatch -eq 1 ]; then
    echo "$name: FAILED: the streams are equal, but a mismatch was expected"
    exit 1
  fi
  echo "$name: ok: the same stream as glidepath sim"
  exit 0
fi
if [ $expect_mismatch -eq 1 ]; then
  echo "$name: ok: mismatch detected, as expected"
  exit 0
fi
echo "$name: FAILED: the stream differs from glidepath sim's"
exit 1
