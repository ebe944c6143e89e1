# section_sizes.awk: sums `size -A` output (one "name size addr" line per section, for an image
# or for every object of an archive) by kind. Prints "TEXT RODATA DATA BSS". Read-only tables
# (.ARM.exidx, .init_array) count as rodata; the reserved .stack is not counted.
$1 ~ /^\.text/ { text += $2 }
$1 ~ /^\.rodata/ || $1 ~ /^\.ARM\.exidx/ || $1 ~ /^\.init_array/ { rodata += $2 }
$1 ~ /^\.data/ { data += $2 }
$1 ~ /^\.bss/ { bss += $2 }
END { printf "%d %d %d %d\n", text, rodata, data, bss }
