#!/usr/bin/env bash
# check_installed_core.sh: the core as a library a firmware project takes in. Installs the core
# component of a glidepath build into a fresh prefix (cmake --install --component core), or takes
# the source tree with add_subdirectory, builds the out-of-tree firmware of out_of_tree/ (its own
# CMakeLists.txt) against it, and runs it under QEMU with check_plan_stream.sh against the
# summary.json of `glidepath sim` on the same plan.
#
#   check_installed_core.sh --package|--source GLIDEPATH_BUILD_DIR WORK_DIR PLAN_DIR SUMMARY.json QEMU MACHINE [qemu args...]
# GLIDEPATH_BUILD_DIR is the configured cross build (its cache gives the toolchain file and CPU).
# Exit: 0 when the firmware builds and streams glidepath sim's ticks and hash; 1 otherwise; 2 on bad usage.
set -uo pipefail

if [ $# -lt 7 ] || { [ "$1" != --package ] && [ "$1" != --source ]; }; then
  echo "usage: check_installed_core.sh --package|--source GLIDEPATH_BUILD_DIR WORK_DIR PLAN_DIR SUMMARY.json QEMU MACHINE [qemu args...]" >&2
  exit 2
fi
mode="$1" build="$2" work="$3" plan_dir="$4" summary="$5" qemu="$6" machine="$7"
shift 7
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source_dir="$(cd "$here/../.." && pwd)"
name="check_installed_core ($mode)"

cache_value() { sed -nE "s/^$1:[A-Z]+=(.*)$/\1/p" "$build/CMakeCache.txt"; }
toolchain_file="$(cache_value CMAKE_TOOLCHAIN_FILE)"
cpu="$(cache_value GLIDEPATH_ARM_CPU)"
if [ -z "$toolchain_file" ] || [ -z "$cpu" ]; then
  echo "$name: $build is not a configured cross build (no CMAKE_TOOLCHAIN_FILE or GLIDEPATH_ARM_CPU)"
  exit 1
fi

rm -rf "$work"
mkdir -p "$work"
configure_args=(-S "$here/out_of_tree" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=MinSizeRel
  "-DCMAKE_TOOLCHAIN_FILE=$toolchain_file" "-DGLIDEPATH_ARM_CPU=$cpu"
  "-DGLIDEPATH_PLAN_DIR=$plan_dir" "-DGLIDEPATH_BOARD_DIR=$here")
if [ "$mode" = --package ]; then
  if ! cmake --install "$build" --prefix "$work/prefix" --component core >"$work/install.log" 2>&1; then
    cat "$work/install.log"
    echo "$name: FAILED: cmake --install of the core component"
    exit 1
  fi
  # What the package holds: the archive, the headers, the CMake files; nothing of the host side.
  for file in lib/libglidepath_core.a include/glidepath/planner/plan_runner.h \
              lib/cmake/glidepath/glidepath-config.cmake lib/cmake/glidepath/glidepath-core-targets.cmake; do
    if [ ! -f "$work/prefix/$file" ]; then
      echo "$name: FAILED: the installed package has no $file"
      exit 1
    fi
  done
  configure_args+=("-DCMAKE_PREFIX_PATH=$work/prefix")
else
  configure_args+=("-DGLIDEPATH_SOURCE_DIR=$source_dir")
fi
if ! cmake "${configure_args[@]}" >"$work/configure.log" 2>&1 || ! cmake --build "$work/build" >"$work/build.log" 2>&1; then
  cat "$work/configure.log" "$work/build.log" 2>/dev/null
  echo "$name: FAILED: the out-of-tree firmware did not configure or build"
  exit 1
fi
if [ "$mode" = --source ] && [ -d "$work/build/glidepath/toolchain" ]; then
  echo "$name: FAILED: add_subdirectory built more than the core (glidepath/toolchain exists)"
  exit 1
fi
grep -E '^-- glidepath ' "$work/configure.log"
exec "$here/check_plan_stream.sh" "$qemu" "$machine" "$work/build/firmware.elf" "$summary" "$@"
