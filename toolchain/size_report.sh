#!/usr/bin/env bash
# size_report.sh: flash and RAM of firmware_core and of the bare-metal images for Cortex-M4 and
# Cortex-M0+, and the interpolator's instructions per axis-tick, counted deterministically
# under QEMU (-icount), with the share of a 168 MHz Cortex-M4 that six axes at 10 kHz take.
#   ./toolchain/size_report.sh [--json FILE]
#       builds the release glidepath (which plans the plan_firmware images), then the cortex-m4 and
#       cortex-m0plus presets as needed; prints markdown tables, and with --json also writes the
#       figures to FILE: {"images": [{"cpu", "image", "core_flash", "flash", "ram",
#       "plan_runner_ram" (null without a PlanRunner)}, ...],
#       "interpolator_instructions_per_axis_tick": {CPU: X}, "runtime_instructions_per_tick":
#       {CPU: {PLAN: Z}}} (bytes; RAM without the stack; instructions exact under QEMU -icount)
# GLIDEPATH_JOBS=N sets the parallel build jobs. Needs the packages `./toolchain/dev` installs.
set -euo pipefail

json_out=""
if [ "${1:-}" = "--json" ]; then
  [ -n "${2:-}" ] || { echo "size_report: --json needs a FILE" >&2; exit 2; }
  json_out="$2"
elif [ -n "${1:-}" ]; then
  echo "usage: size_report.sh [--json FILE]" >&2
  exit 2
fi
json_images=()
declare -A json_per_axis_tick json_runtime

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
baremetal="$root/toolchain/baremetal"
jobs="${GLIDEPATH_JOBS:-$(nproc)}"
presets=(cortex-m4 cortex-m0plus)
declare -A cost_machine=([cortex-m4]=mps2-an386 [cortex-m0plus]=mps2-an385)
# Images worth reporting, the firmware examples first (one per example plan; the negative
# test's plan is left out); those not built are skipped.
images=(plan_firmware_camera_slider plan_firmware_gantry_catmull_rom plan_firmware_scurve_single_axis
        plan_firmware_arc_constant_speed plan_firmware_six_axis_10khz stream_check tick_cost core_selftest)

# The plan firmware embeds plans that the release build's glidepath makes.
host_glidepath="$root/build/release/host_sim/cli/glidepath"
[ -f build/release/build.ninja ] || cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs" --target glidepath >/dev/null
for preset in "${presets[@]}"; do
  cmake --preset "$preset" -DGLIDEPATH_HOST_GLIDEPATH="$host_glidepath" >/dev/null
  cmake --build --preset "$preset" -j "$jobs" >/dev/null
done

# sizes KIND FILE [MAP]: "FLASH RAM" in bytes; flash = .text + .rodata, RAM = .data + .bss.
sizes() {
  local text rodata data bss
  case "$1" in
    file) read -r text rodata data bss < <(arm-none-eabi-size -A "$2" | awk -f "$baremetal/section_sizes.awk") ;;
    core-in-map) read -r text rodata data bss < <(awk -v archive=libglidepath_core.a -f "$baremetal/map_sizes.awk" "$2") ;;
  esac
  echo "$((text + rodata)) $((data + bss))"
}

echo "## Flash and RAM (bytes; flash = .text + .rodata, RAM = .data + .bss; the stack is not counted)"
echo
echo "\"firmware_core linked\" counts only what the linker took from libglidepath_core.a; the core's"
echo "templates (PlanRunner, the interpolator) are compiled into the image's own objects."
echo
echo "| build | what | firmware_core linked: flash | RAM | whole image: flash | RAM |"
echo "|---|---|---:|---:|---:|---:|"
for preset in "${presets[@]}"; do
  dir="build/$preset"
  read -r flash ram < <(sizes file "$dir/firmware_core/libglidepath_core.a")
  echo "| $preset | libglidepath_core.a, every object (before --gc-sections) | $flash | $ram | | |"
  for image in "${images[@]}"; do
    elf="$dir/toolchain/baremetal/$image.elf"
    [ -f "$elf" ] || continue
    read -r core_flash core_ram < <(sizes core-in-map "${elf%.elf}.map")
    read -r flash ram < <(sizes file "$elf")
    echo "| $preset | $image.elf | $core_flash | $core_ram | $flash | $ram |"
    runner_hex="$(arm-none-eabi-nm -S -C "$elf" | awk '/[ :]g_runner$/ { size = $2 } END { print size }')"
    runner_ram=null
    [ -z "$runner_hex" ] || runner_ram=$((16#$runner_hex))
    json_images+=("{\"cpu\": \"$preset\", \"image\": \"$image\", \"core_flash\": $core_flash, \"flash\": $flash, \"ram\": $ram, \"plan_runner_ram\": $runner_ram}")
  done
done
echo
echo "## Interpolator cost (tick_cost.elf under qemu-system-arm -icount shift=3: exact instruction counts, +-5 per tick)"
echo
echo "| build | machine | 1 axis: per tick, avg / max | 6 axes: per tick, avg / max | per axis-tick (6-axis tick / 6) | per added axis |"
echo "|---|---|---:|---:|---:|---:|"
declare -A six_avg six_max
for preset in "${presets[@]}"; do
  machine="${cost_machine[$preset]}"
  out="$("$baremetal/run_qemu.sh" qemu-system-arm "$machine" "build/$preset/toolchain/baremetal/tick_cost.elf" \
         '^tick_cost: per axis-tick' 120 -icount shift=3,align=off,sleep=off)" || {
    printf '%s\n' "$out" >&2
    echo "size_report: tick_cost failed on $machine" >&2
    exit 1
  }
  one="$(sed -nE 's/^tick_cost: 1 axis: ([0-9.]+) per tick on average, ([0-9]+) at most$/\1 \/ \2/p' <<<"$out")"
  six="$(sed -nE 's/^tick_cost: 6 axes: ([0-9.]+) per tick on average, ([0-9]+) at most$/\1 \/ \2/p' <<<"$out")"
  per_axis="$(sed -nE 's/^tick_cost: per axis-tick: ([0-9.]+) instructions.*each added axis: ([0-9.]+)$/\1 | \2/p' <<<"$out")"
  echo "| $preset | $machine | $one | $six | $per_axis |"
  six_avg[$preset]="${six%% *}"
  json_per_axis_tick[$preset]="${per_axis%% *}"
  six_max[$preset]="${six##* }"
done

echo
echo "## The whole runtime on real plans (plan_cost_*.elf under -icount: PlanRunner::Tick in SysTick, PlanStep in the main loop)"
echo
echo "| build | machine | plan | axes | ticks | Tick: avg / max | segments | PlanStep per segment: avg / max | both per tick | per axis-tick |"
echo "|---|---|---|---:|---:|---:|---:|---:|---:|---:|"
for preset in "${presets[@]}"; do
  machine="${cost_machine[$preset]}"
  for elf in "build/$preset/toolchain/baremetal"/plan_cost_*.elf; do
    [ -f "$elf" ] || continue
    out="$("$baremetal/run_qemu.sh" qemu-system-arm "$machine" "$elf" '^plan_firmware: done$' 120 \
           -icount shift=3,align=off,sleep=off)" || {
      printf '%s\n' "$out" >&2
      echo "size_report: $(basename "$elf") failed on $machine" >&2
      exit 1
    }
    plan="$(sed -nE 's/^plan_firmware: plan (.*)$/\1/p' <<<"$out")"
    axes="$(sed -nE 's/^plan_firmware: axes ([0-9]+)$/\1/p' <<<"$out")"
    ticks="$(sed -nE 's/^plan_firmware: ticks ([0-9]+)$/\1/p' <<<"$out")"
    tick="$(sed -nE 's/^plan_cost: tick .*: [0-9]+ calls, ([0-9.]+) instructions on average, ([0-9]+) at most$/\1 \/ \2/p' <<<"$out")"
    segments="$(sed -nE 's/^plan_cost: planner step .*: ([0-9]+) calls, .*$/\1/p' <<<"$out")"
    step="$(sed -nE 's/^plan_cost: planner step .*: [0-9]+ calls, ([0-9.]+) instructions on average, ([0-9]+) at most$/\1 \/ \2/p' <<<"$out")"
    both="$(sed -nE 's/^plan_cost: runtime per tick .*: ([0-9.]+) instructions on average$/\1/p' <<<"$out")"
    per_axis="$(awk -v b="$both" -v a="$axes" 'BEGIN { printf "%.1f", b / a }')"
    echo "| $preset | $machine | $plan | $axes | $ticks | $tick | $segments | $step | $both | $per_axis |"
    json_runtime[$preset]+="${json_runtime[$preset]:+, }\"$plan\": $both"
    if [ "$preset" = cortex-m4 ] && [ "$plan" = six_axis_10khz ]; then
      plan_both="$both" plan_tick_max="${tick##* }"
    fi
  done
done

echo
awk -v avg="${six_avg[cortex-m4]}" -v max="${six_max[cortex-m4]}" 'BEGIN {
  rate = 10000; clock = 168e6
  printf "The interpolator alone (tick_cost), six axes at 10 kHz on a 168 MHz Cortex-M4: %.0f instructions per tick on average (%d at most),\n", avg, max
  printf "%.2f M instructions/s: %.1f %% of the CPU at one cycle per instruction, %.1f %% at two\n", avg * rate / 1e6, 100 * avg * rate / clock, 200 * avg * rate / clock
  printf "(loads, taken branches and flash wait states cost extra cycles); the worst tick takes %.1f us at one cycle per instruction.\n", max / clock * 1e6
}'
if [ -n "${plan_both:-}" ]; then
  awk -v both="$plan_both" -v max="$plan_tick_max" 'BEGIN {
    rate = 10000; clock = 168e6
    printf "\nThe whole runtime on a real six-axis plan at 10 kHz (six_axis_10khz: PlanRunner::Tick plus the planner stage):\n"
    printf "%.0f instructions per tick on average, %.2f M instructions/s: %.1f %% of a 168 MHz Cortex-M4 at one cycle per\n", both, both * rate / 1e6, 100 * both * rate / clock
    printf "instruction, %.1f %% at two; its longest tick (the interrupt) is %d instructions, %.1f us.\n", 200 * both * rate / clock, max, max / clock * 1e6
  }'
fi

if [ -n "$json_out" ]; then
  {
    printf '{"images": ['
    for i in "${!json_images[@]}"; do printf '%s%s' "$([ "$i" -gt 0 ] && echo ', ')" "${json_images[$i]}"; done
    printf '],\n "interpolator_instructions_per_axis_tick": {'
    sep=""
    for preset in "${presets[@]}"; do printf '%s"%s": %s' "$sep" "$preset" "${json_per_axis_tick[$preset]}"; sep=", "; done
    printf '},\n "runtime_instructions_per_tick": {'
    sep=""
    for preset in "${presets[@]}"; do printf '%s"%s": {%s}' "$sep" "$preset" "${json_runtime[$preset]:-}"; sep=", "; done
    printf '}}\n'
  } > "$json_out.partial"
  mv "$json_out.partial" "$json_out"
fi
