# map_sizes.awk: sums the input sections of a GNU ld map file by kind (text, rodata, data, bss),
# for the objects of one archive (-v archive=libglidepath_core.a) as linked into the image.
# Prints "TEXT RODATA DATA BSS". Mergeable string sections count at their size before merging.
# Only the part after "Linker script and memory map" counts: the list of discarded input
# sections before it has the same shape.

function kind(section) {
  if (section ~ /^\.(text|vectors)/ || section ~ /^\.glue_7/) return "text"
  if (section ~ /^\.rodata/ || section ~ /^\.ARM\.exidx/ || section ~ /^\.init_array/) return "rodata"
  if (section ~ /^\.data/) return "data"
  if (section ~ /^\.bss/ || section == "COMMON") return "bss"
  return ""
}

# "0x1a2b" -> 6699 (mawk, Debian's default awk, has no strtonum).
function hex(text,    i, n) {
  n = 0
  text = tolower(substr(text, 3))
  for (i = 1; i <= length(text); i++) n = n * 16 + index("0123456789abcdef", substr(text, i, 1)) - 1
  return n
}

function add(section, size, file,    k, n) {
  k = kind(section)
  if (k == "") return
  n = hex(size)
  if (index(file, archive "(") > 0) core[k] += n
}

/^Linker script and memory map/ { in_map = 1; next }
!in_map { next }

# An input section line: " .text.foo 0xADDR 0xSIZE file", or " .text.foo" alone when the name
# is long, with "0xADDR 0xSIZE file" on the next line.
/^ [^ *]/ {
  if (NF >= 4 && $2 ~ /^0x/ && $3 ~ /^0x/) { add($1, $3, $4); pending = ""; next }
  if (NF == 1) { pending = $1; next }
}
pending != "" && NF >= 3 && $1 ~ /^0x/ && $2 ~ /^0x/ { add(pending, $2, $3); pending = ""; next }
{ pending = "" }

END { printf "%d %d %d %d\n", core["text"], core["rodata"], core["data"], core["bss"] }
