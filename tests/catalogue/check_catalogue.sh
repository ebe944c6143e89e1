#!/usr/bin/env bash
# check_catalogue.sh README BUILD_DIR: every test that the catalogue of bad input and faults in
# tests/README.md names is a test that ctest knows in BUILD_DIR, so that the catalogue cannot
# promise a proof that was renamed or deleted.
# A name is a backticked `Suite.Test` in a table row of the catalogue; a parameterized one may be
# written `Prefix/Suite.Test/A|B` and matches ctest's `Prefix/Suite.Test/...` names.
set -euo pipefail
readme="$1" build="$2"

known="$(ctest --test-dir "$build" -N | sed -nE 's/^ *Test +#[0-9]+: +//p')"
[ -n "$known" ] || { echo "check_catalogue: ctest lists no test in $build" >&2; exit 1; }

# The rows of the catalogue section: from its heading to the next level-2 heading.
rows="$(awk '/^## Catalogue/ {on = 1; next} /^## / {on = 0} on && /^\|/' "$readme")"
names="$(grep -oE '`[A-Za-z0-9_/]+\.[A-Za-z0-9_./|]+`' <<<"$rows" | tr -d '`' | sort -u)"
count=0 missing=0
while IFS= read -r name; do
  [ -n "$name" ] || continue
  count=$((count + 1))
  base="${name%%|*}"            # Links/ModbusFault.Test/Tcp|Rtu -> Links/ModbusFault.Test/Tcp
  case "$name" in *'|'*) base="${base%/*}/" ;; esac
  if ! grep -qF -- "$base" <<<"$known"; then
    echo "check_catalogue: $readme names \`$name\`, which is no ctest test in $build" >&2
    missing=$((missing + 1))
  fi
done <<<"$names"
[ "$count" -gt 0 ] || { echo "check_catalogue: no test names found in the catalogue of $readme" >&2; exit 1; }
if [ "$missing" -ne 0 ]; then
  echo "check_catalogue: $missing of $count names missing" >&2
  exit 1
fi
echo "check_catalogue: all $count tests the catalogue names exist"
