#!/usr/bin/env bash
# check_layering.sh CXX ALLOWED.cc FORBIDDEN.cc INCLUDE_DIR...: ALLOWED compiles with -I each
# INCLUDE_DIR, FORBIDDEN does not, and fails for a missing header (not for some other reason).
set -uo pipefail
cxx="$1" allowed="$2" forbidden="$3"
shift 3
flags=(-std=c++17 -fsyntax-only)
for dir in "$@"; do flags+=("-I$dir"); done
if ! "$cxx" "${flags[@]}" "$allowed"; then
  echo "check_layering: $allowed does not compile with the stage's include path" >&2
  exit 1
fi
if errors="$("$cxx" "${flags[@]}" "$forbidden" 2>&1)"; then
  echo "check_layering: $forbidden compiles: the stage can reach a header it may not use" >&2
  exit 1
fi
if ! grep -q "No such file or directory" <<<"$errors"; then
  echo "check_layering: $forbidden failed for another reason:" >&2
  echo "$errors" >&2
  exit 1
fi
echo "check_layering: the stage sees its own headers and not the forbidden one"
