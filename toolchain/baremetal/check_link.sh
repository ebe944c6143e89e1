#!/usr/bin/env bash
# check_link.sh: rejects a linked bare-metal image that pulls in the heap, C++ exceptions, RTTI
# or any floating-point helper, by reading its symbol table (no -Wl,--wrap tricks: what nm
# lists is what the image contains). Then prints the core's and the image's flash and RAM, and
# with --core-flash-max rejects an image whose linked core takes more flash than that (kind
# core-flash: the ceiling that keeps the flash cut from growing back).
#
#   check_link.sh --nm NM --elf IMAGE.elf [--map IMAGE.map --size SIZE --archive libglidepath_core.a
#                 [--core-flash-max BYTES]]
#   check_link.sh ... --expect-reject heap,float   the negative test: passes only when the check
#                                                  fails and names each of these kinds
# Exit: 0 clean (or, with --expect-reject, rejected as expected), 1 rejected (or, with
# --expect-reject, not rejected as expected), 2 bad usage or unreadable input.
set -euo pipefail

nm="" size="" elf="" map="" archive="" expect="" core_flash_max=""
while [ $# -gt 0 ]; do
  case "$1" in
    --nm) nm="$2"; shift 2 ;;
    --size) size="$2"; shift 2 ;;
    --elf) elf="$2"; shift 2 ;;
    --map) map="$2"; shift 2 ;;
    --archive) archive="$2"; shift 2 ;;
    --expect-reject) expect="$2"; shift 2 ;;
    --core-flash-max) core_flash_max="$2"; shift 2 ;;
    *) echo "check_link: unknown argument: $1" >&2; exit 2 ;;
  esac
done
if [ -z "$nm" ] || [ -z "$elf" ]; then
  echo "usage: check_link.sh --nm NM --elf IMAGE.elf [--map MAP --size SIZE --archive LIB.a [--core-flash-max BYTES]] [--expect-reject KINDS]" >&2
  exit 2
fi
if [ -n "$core_flash_max" ] && { [ -z "$map" ] || ! [[ "$core_flash_max" =~ ^[0-9]+$ ]]; }; then
  echo "check_link: --core-flash-max needs --map and a byte count" >&2
  exit 2
fi
[ -r "$elf" ] || { echo "check_link: cannot read $elf" >&2; exit 2; }

# Forbidden symbols by kind, as extended regular expressions on the mangled names.
declare -A forbidden=(
  [heap]='^(malloc|free|calloc|realloc|memalign|aligned_alloc|posix_memalign|_(malloc|free|calloc|realloc|memalign)_r|_sbrk(_r)?)$'
  [new-delete]='^_Zn[wa][jm]|^_Zd[la]Pv'
  [exceptions]='^(__cxa_(throw|rethrow|allocate_exception|free_exception|begin_catch|end_catch)|__gxx_personality_v0|_Unwind_(Resume|RaiseException))$'
  [rtti]='^_ZTI'
  [float]='^__aeabi_[df]|^__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)[sdtx]f[23]$|^__float(un)?[sdt]i[sdtx]f$|^__fix(uns)?[sdtx]f[sdt]i$|^__(extend|trunc)[sdtx]f[sdtx]f2$|^__powi[sdtx]f2$'
)
kinds=(heap new-delete exceptions rtti float)
known_kinds=("${kinds[@]}" core-flash)

symbols="$("$nm" -P "$elf" | awk '{print $1}' | sort -u)" || { echo "check_link: $nm failed on $elf" >&2; exit 2; }
[ -n "$symbols" ] || { echo "check_link: $elf has no symbols" >&2; exit 2; }

name="$(basename "$elf")"
found_kinds=()
for kind in "${kinds[@]}"; do
  hits="$(grep -E "${forbidden[$kind]}" <<<"$symbols" || true)"
  if [ -n "$hits" ]; then
    found_kinds+=("$kind")
    echo "check_link: $name: forbidden ($kind): $(tr '\n' ' ' <<<"$hits")"
  fi
done

# Sizes: what the core's objects put into this image (from the map, after --gc-sections), the
# core archive as a whole (every object, before the linker drops anything) and the whole image.
if [ -n "$map" ]; then
  if [ ! -r "$map" ] || [ -z "$size" ] || [ ! -r "$archive" ]; then
    echo "check_link: --map needs a readable map, --size and a readable --archive" >&2
    exit 2
  fi
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
  report() {  # report SUBJECT TEXT RODATA DATA BSS
    printf 'check_link: %s: flash %d bytes (.text %d + .rodata %d), RAM %d bytes (.data %d + .bss %d)\n' \
      "$1" $(($2 + $3)) "$2" "$3" $(($4 + $5)) "$4" "$5"
  }
  lib="$(basename "$archive")"
  read -r text rodata data bss < <(awk -v archive="$lib" -f "$here/map_sizes.awk" "$map")
  report "$name: firmware_core linked (${lib} objects in the image)" "$text" "$rodata" "$data" "$bss"
  if [ -n "$core_flash_max" ] && [ $((text + rodata)) -gt "$core_flash_max" ]; then
    found_kinds+=(core-flash)
    echo "check_link: $name: firmware_core linked takes $((text + rodata)) bytes of flash, above its ceiling of $core_flash_max"
  fi
  read -r text rodata data bss < <("$size" -A "$archive" | awk -f "$here/section_sizes.awk")
  report "firmware_core archive $lib (all objects, before --gc-sections)" "$text" "$rodata" "$data" "$bss"
  read -r text rodata data bss < <("$size" -A "$elf" | awk -f "$here/section_sizes.awk")
  report "$name: whole image" "$text" "$rodata" "$data" "$bss"
fi

if [ -z "$expect" ]; then
  if [ ${#found_kinds[@]} -gt 0 ]; then
    echo "check_link: $name: REJECTED: links ${found_kinds[*]}"
    exit 1
  fi
  echo "check_link: $name: ok: no heap, exceptions, RTTI or floating point"
  exit 0
fi

# The negative test: every expected kind must have been found.
missing=()
IFS=',' read -r -a expected_kinds <<<"$expect"
for kind in "${expected_kinds[@]}"; do
  [[ " ${known_kinds[*]} " == *" $kind "* ]] || { echo "check_link: unknown kind: $kind" >&2; exit 2; }
  [[ " ${found_kinds[*]} " == *" $kind "* ]] || missing+=("$kind")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "check_link: $name: the check MISSED: ${missing[*]} (it found: ${found_kinds[*]:-nothing})"
  exit 1
fi
echo "check_link: $name: rejected as expected (${found_kinds[*]})"
