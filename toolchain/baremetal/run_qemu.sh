#!/usr/bin/env bash
# run_qemu.sh: boots a bare-metal image on a QEMU machine with semihosting and checks that it
# exits 0 and prints a line matching a pattern. Used by the ctests of the Cortex-M builds.
#
#   run_qemu.sh QEMU MACHINE IMAGE.elf PATTERN [TIMEOUT_SECONDS] [extra qemu arguments...]
# Exit: 0 when the program exited 0 and printed PATTERN (an extended regular expression);
# 1 otherwise (the output is shown); 2 on bad usage.
set -uo pipefail

if [ $# -lt 4 ]; then
  echo "usage: run_qemu.sh QEMU MACHINE IMAGE.elf PATTERN [TIMEOUT_SECONDS] [qemu args...]" >&2
  exit 2
fi
qemu="$1" machine="$2" image="$3" pattern="$4"
seconds="${5:-60}"
shift $(( $# < 5 ? $# : 5 ))

output="$(timeout --kill-after=5 "$seconds" "$qemu" -M "$machine" -nographic -monitor none \
  -semihosting-config enable=on,target=native -kernel "$image" "$@" </dev/null 2>&1)"
status=$?
printf '%s\n' "$output"

if [ $status -eq 124 ] || [ $status -eq 137 ]; then
  echo "run_qemu: $(basename "$image") on $machine: no exit within ${seconds} s"
  exit 1
fi
if [ $status -ne 0 ]; then
  echo "run_qemu: $(basename "$image") on $machine: exit status $status"
  exit 1
fi
if ! grep -Eq -- "$pattern" <<<"$output"; then
  echo "run_qemu: $(basename "$image") on $machine: no line matches: $pattern"
  exit 1
fi
echo "run_qemu: $(basename "$image") on $machine: ok"
