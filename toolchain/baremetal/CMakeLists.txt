# Bare-metal programs that link firmware_core for Cortex-M (see toolchain/README.md), the link
# check that keeps the heap, exceptions and floating point out of every one of them, and their
# runs under QEMU.

# The board each CPU is built for: the linker script and the QEMU machines that boot the image
# (the first one is an MPS2 board, which has the timer the instruction counter needs).
if(GLIDEPATH_ARM_CPU STREQUAL "cortex-m4")
  set(board_script mps2_an386.ld)
  set(qemu_machines mps2-an386)
elseif(GLIDEPATH_ARM_CPU STREQUAL "cortex-m0plus")
  # QEMU has no Cortex-M0+ board. The ARMv6-M image runs on the AN385's Cortex-M3 (which
  # executes every ARMv6-M instruction) and on the micro:bit's Cortex-M0 (which, like the M0+,
  # faults on anything ARMv6-M lacks, so it also proves the image has no ARMv7-M instruction).
  set(board_script armv6m.ld)
  set(qemu_machines mps2-an385 microbit)
elseif(GLIDEPATH_ARM_CPU STREQUAL "cortex-m3")
  set(board_script armv6m.ld)
  set(qemu_machines mps2-an385)
else()
  message(FATAL_ERROR "toolchain/baremetal: no board for GLIDEPATH_ARM_CPU=${GLIDEPATH_ARM_CPU}")
endif()
list(GET qemu_machines 0 mps2_machine)
set(cpu ${GLIDEPATH_ARM_CPU})

# The most flash the linked core may take in the plan firmware (bytes, .text + .rodata of the
# libglidepath_core.a objects in the map), checked by the link check of every plan_firmware_* and
# plan_cost_* image: the figure the flash cut reached, so that it cannot grow back unnoticed (the
# streamed image, plan_stream_long_program, links the chunk reader besides and is not held to
# it). Issue 17's targets are 12288 on the Cortex-M4 and 13312 on the Cortex-M0+; lower these as
# the core shrinks (toolchain/README.md). The flash cuts reached 12870 and 13978; the segment
# builder's 64-bit fast paths (the planner stage's instructions halved) added 1702 and 1952; the
# leaner plan reader, profile and arc table took 619 and 623 back, the compact segment builder
# and 128-bit helpers (one exact Dot, one normalized builder) 1797 and 2119 more: 12156 and 13188.
set(core_flash_ceiling_cortex-m4 12156)
set(core_flash_ceiling_cortex-m0plus 13188)
set(core_flash_ceiling "${core_flash_ceiling_${cpu}}")

if(BUILD_TESTING)
  find_program(GLIDEPATH_ARM_NM NAMES arm-none-eabi-nm REQUIRED)
  find_program(GLIDEPATH_ARM_SIZE NAMES arm-none-eabi-size REQUIRED)
  find_program(GLIDEPATH_QEMU_SYSTEM_ARM NAMES qemu-system-arm)
  if(NOT GLIDEPATH_QEMU_SYSTEM_ARM)
    message(WARNING "qemu-system-arm not found: the ${cpu} images are built and checked, not run")
  endif()
endif()
set(check_link ${CMAKE_CURRENT_SOURCE_DIR}/check_link.sh)
set(run_qemu ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu.sh)
# QEMU options under which the instruction counter is exact (see instruction_counter.h).
set(GLIDEPATH_QEMU_ICOUNT -icount shift=3,align=off,sleep=off)

# Reset, vector table, traps and the semihosting console, linked into every image.
add_library(glidepath_baremetal_runtime OBJECT startup.cc semihosting.cc)
target_link_libraries(glidepath_baremetal_runtime PRIVATE glidepath::core glidepath_core_rules)

# glidepath_add_firmware(NAME SOURCES ... [LIBS ...] [NO_LINK_CHECK]): NAME.elf and NAME.map for
# this board, with newlib nano (and rdimon for any system call newlib itself needs), our own
# startup instead of crt0, the core's compiler rules, and the ctest ${cpu}.link_check.NAME.
function(glidepath_add_firmware name)
  cmake_parse_arguments(ARG "NO_LINK_CHECK" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:glidepath_baremetal_runtime>)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${name} PRIVATE glidepath::core ${ARG_LIBS})
  if(NOT ARG_NO_LINK_CHECK)
    target_link_libraries(${name} PRIVATE glidepath_core_rules)
  endif()
  target_link_options(${name} PRIVATE
    -nostartfiles --specs=nano.specs --specs=rdimon.specs
    -L${CMAKE_CURRENT_FUNCTION_LIST_DIR}/ld -T${board_script}
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map -Wl,--cref)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS
    ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/ld/${board_script} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/ld/sections.ld)
  if(BUILD_TESTING AND NOT ARG_NO_LINK_CHECK)
    set(ceiling)
    if(core_flash_ceiling AND name MATCHES "^plan_(firmware|cost)_")
      set(ceiling --core-flash-max ${core_flash_ceiling})
    endif()
    add_test(NAME ${cpu}.link_check.${name}
      COMMAND ${check_link} --nm ${GLIDEPATH_ARM_NM} --elf $<TARGET_FILE:${name}>
              --map $<TARGET_FILE_DIR:${name}>/${name}.map
              --size ${GLIDEPATH_ARM_SIZE} --archive $<TARGET_FILE:glidepath::core> ${ceiling})
  endif()
endfunction()

# glidepath_add_qemu_test(IMAGE MACHINE PATTERN [ICOUNT]): ctest ${cpu}.qemu.MACHINE.IMAGE, which
# boots IMAGE.elf and passes when it exits 0 having printed a line matching PATTERN.
function(glidepath_add_qemu_test image machine pattern)
  cmake_parse_arguments(ARG "ICOUNT" "" "" ${ARGN})
  if(NOT BUILD_TESTING OR NOT GLIDEPATH_QEMU_SYSTEM_ARM)
    return()
  endif()
  set(extra)
  if(ARG_ICOUNT)
    set(extra ${GLIDEPATH_QEMU_ICOUNT})
  endif()
  add_test(NAME ${cpu}.qemu.${machine}.${image}
    COMMAND ${run_qemu} ${GLIDEPATH_QEMU_SYSTEM_ARM} ${machine} $<TARGET_FILE:${image}> "${pattern}" 120 ${extra})
  set_tests_properties(${cpu}.qemu.${machine}.${image} PROPERTIES TIMEOUT 150)
endfunction()

# The core's public API run on the target, on every machine.
glidepath_add_firmware(core_selftest SOURCES core_selftest.cc)
foreach(machine IN LISTS qemu_machines)
  glidepath_add_qemu_test(core_selftest ${machine} "^core selftest: [0-9]+ of [0-9]+ checks passed, all ok")
endforeach()

# The instruction counter, checked against a loop of known length.
glidepath_add_firmware(icount_calibration SOURCES icount_calibration.cc instruction_counter.cc)
glidepath_add_qemu_test(icount_calibration ${mps2_machine} "^icount calibration: exact" ICOUNT)

# The interpolator's instructions per tick (the cost report of toolchain/size_report.sh).
glidepath_add_firmware(tick_cost SOURCES tick_cost.cc instruction_counter.cc)
# Issue 17's targets per axis-tick (six-axis tick / 6): above them the image fails, and this test.
if(cpu STREQUAL "cortex-m4")
  target_compile_definitions(tick_cost PRIVATE GLIDEPATH_AXIS_TICK_BUDGET=36)
elseif(cpu STREQUAL "cortex-m0plus")
  target_compile_definitions(tick_cost PRIVATE GLIDEPATH_AXIS_TICK_BUDGET=80)
endif()
glidepath_add_qemu_test(tick_cost ${mps2_machine} "^tick_cost: per axis-tick: [0-9]+" ICOUNT)

# The synthetic program streamed as firmware streams a plan: producer in the main loop,
# interpolator in the SysTick interrupt; the hash must equal the host's (tests/toolchain/).
# Under -icount the interrupts fall on the same instructions every run; without it they follow
# the host's clock, and the stream must not change.
glidepath_add_firmware(stream_check SOURCES stream_check.cc periodic_tick.cc)
set(stream_ok "^stream: ok: interrupt-driven, inline and expected streams are identical")
glidepath_add_qemu_test(stream_check ${mps2_machine} "${stream_ok}" ICOUNT)
if(BUILD_TESTING AND GLIDEPATH_QEMU_SYSTEM_ARM)
  add_test(NAME ${cpu}.qemu.${mps2_machine}.stream_check.real_time
    COMMAND ${run_qemu} ${GLIDEPATH_QEMU_SYSTEM_ARM} ${mps2_machine} $<TARGET_FILE:stream_check> "${stream_ok}" 120)
  set_tests_properties(${cpu}.qemu.${mps2_machine}.stream_check.real_time PROPERTIES TIMEOUT 150)
endif()

# The link check's negative test: an image that breaks the rules on purpose (calls new, computes
# in double) must be rejected, and for each of those reasons.
glidepath_add_firmware(rule_breaker SOURCES bad_object.cc NO_LINK_CHECK)
if(BUILD_TESTING)
  add_test(NAME ${cpu}.link_check.rejects_rule_breaker
    COMMAND ${check_link} --nm ${GLIDEPATH_ARM_NM} --elf $<TARGET_FILE:rule_breaker>
            --expect-reject heap,new-delete,float)
  # The flash ceiling's negative test: tick_cost's core (the interpolator's segment builder,
  # some KB) against a ceiling of one byte must be rejected for it.
  add_test(NAME ${cpu}.link_check.rejects_core_above_its_flash_ceiling
    COMMAND ${check_link} --nm ${GLIDEPATH_ARM_NM} --elf $<TARGET_FILE:tick_cost>
            --map $<TARGET_FILE_DIR:tick_cost>/tick_cost.map
            --size ${GLIDEPATH_ARM_SIZE} --archive $<TARGET_FILE:glidepath::core>
            --core-flash-max 1 --expect-reject core-flash)
endif()

# The firmware example: a plan made by the host's `glidepath plan` at build time (plan.h),
# streamed through PlanRunner (planner stage in the main loop, interpolator in SysTick), one image
# per scenario. Each ctest runs its image under -icount and compares the tick count and
# stream_fnv1a64 it prints with the summary.json of `glidepath sim` on the same scenario.
set(GLIDEPATH_HOST_GLIDEPATH "" CACHE FILEPATH
    "The host's glidepath executable (build/release/host_sim/cli/glidepath), which makes the plan firmware's plan.h; empty: no plan firmware")
set(plan_scenarios
  ${PROJECT_SOURCE_DIR}/host_sim/examples/camera_slider.json
  ${PROJECT_SOURCE_DIR}/host_sim/examples/gantry_catmull_rom.json
  ${PROJECT_SOURCE_DIR}/host_sim/examples/scurve_single_axis.json
  ${PROJECT_SOURCE_DIR}/host_sim/examples/arc_constant_speed.json
  # Six axes at 10 kHz: the load the cost report quotes, on a real plan.
  ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/six_axis_10khz.json
  # The negative test's plan: scurve_single_axis with its far end moved by one count.
  ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/scurve_single_axis_plus_one_count.json)
if(NOT GLIDEPATH_HOST_GLIDEPATH)
  message(STATUS "plan_firmware skipped: GLIDEPATH_HOST_GLIDEPATH is not set (pass the release build's "
                 "host_sim/cli/glidepath, as ./toolchain/dev does, to build and test the plan firmware images)")
elseif(NOT EXISTS "${GLIDEPATH_HOST_GLIDEPATH}")
  message(FATAL_ERROR "GLIDEPATH_HOST_GLIDEPATH=${GLIDEPATH_HOST_GLIDEPATH} does not exist: build the release "
                      "preset first (cmake --build --preset release --target glidepath), or leave it empty")
else()
  message(STATUS "plan_firmware: plans made by ${GLIDEPATH_HOST_GLIDEPATH}")
  set(check_plan_stream ${CMAKE_CURRENT_SOURCE_DIR}/check_plan_stream.sh)
  # plan_image(IMAGE PLAN_DIR PLAN_NAME [SOURCES...]): plan_firmware.cc built on PLAN_DIR's plan.h.
  function(plan_image image plan_dir plan_name)
    glidepath_add_firmware(${image} SOURCES plan_firmware.cc periodic_tick.cc ${ARGN}
      ${plan_dir}/plan/plan.h ${plan_dir}/plan/plan_capacity.h ${plan_dir}/sim/summary.json)
    target_include_directories(${image} PRIVATE ${plan_dir}/plan)
    target_compile_definitions(${image} PRIVATE GLIDEPATH_PLAN_NAME="${plan_name}")
  endfunction()
  # plan_outputs(SCENARIO PLAN_DIR): PLAN_DIR/plan/ (plan.bin, plan.h, plan_capacity.h) and the
  # expected stream from the simulator, PLAN_DIR/sim/summary.json (both rebuilt when the scenario
  # or the host binary changes).
  function(plan_outputs scenario plan_dir)
    get_filename_component(plan_name ${scenario} NAME_WE)
    add_custom_command(OUTPUT ${plan_dir}/plan/plan.h ${plan_dir}/plan/plan.bin ${plan_dir}/plan/plan_capacity.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${plan_dir}
      COMMAND ${GLIDEPATH_HOST_GLIDEPATH} plan ${scenario} -o ${plan_dir}/plan > ${plan_dir}/plan.log
      COMMAND ${CMAKE_COMMAND} -DPLAN=${plan_dir}/plan/plan.bin -DOUT=${plan_dir}/plan/plan_capacity.h
              -P ${CMAKE_CURRENT_SOURCE_DIR}/plan_capacity.cmake
      DEPENDS ${scenario} ${GLIDEPATH_HOST_GLIDEPATH} ${CMAKE_CURRENT_SOURCE_DIR}/plan_capacity.cmake
      COMMENT "glidepath plan ${plan_name}")
    add_custom_command(OUTPUT ${plan_dir}/sim/summary.json
      COMMAND ${CMAKE_COMMAND} -E make_directory ${plan_dir}
      COMMAND ${GLIDEPATH_HOST_GLIDEPATH} sim ${scenario} -o ${plan_dir}/sim > ${plan_dir}/sim.log
      DEPENDS ${scenario} ${GLIDEPATH_HOST_GLIDEPATH}
      COMMENT "glidepath sim ${plan_name}")
  endfunction()
  foreach(scenario IN LISTS plan_scenarios)
    get_filename_component(plan_name ${scenario} NAME_WE)
    set(plan_dir ${CMAKE_CURRENT_BINARY_DIR}/plans/${plan_name})
    plan_outputs(${scenario} ${plan_dir})
    set(image plan_firmware_${plan_name})
    plan_image(${image} ${plan_dir} ${plan_name})
    # The cost images of three plans: the same program, counting each context's instructions
    # (MPS2 timer 0, so not on the micro:bit); toolchain/size_report.sh prints their figures.
    if(plan_name MATCHES "^(camera_slider|gantry_catmull_rom|six_axis_10khz)$")
      set(cost_image plan_cost_${plan_name})
      plan_image(${cost_image} ${plan_dir} ${plan_name} instruction_counter.cc)
      target_compile_definitions(${cost_image} PRIVATE GLIDEPATH_PLAN_COST)
      # Issue 17's target for the whole runtime, six axes at 10 kHz on the Cortex-M4: above it the
      # image fails, and with it this test.
      if(plan_name STREQUAL "six_axis_10khz" AND cpu STREQUAL "cortex-m4")
        target_compile_definitions(${cost_image} PRIVATE GLIDEPATH_RUNTIME_BUDGET=350)
      endif()
      if(BUILD_TESTING AND GLIDEPATH_QEMU_SYSTEM_ARM)
        add_test(NAME ${cpu}.qemu.${mps2_machine}.${cost_image}.sim_hash
          COMMAND ${check_plan_stream} ${GLIDEPATH_QEMU_SYSTEM_ARM} ${mps2_machine} $<TARGET_FILE:${cost_image}>
                  ${plan_dir}/sim/summary.json ${GLIDEPATH_QEMU_ICOUNT})
        set_tests_properties(${cpu}.qemu.${mps2_machine}.${cost_image}.sim_hash PROPERTIES TIMEOUT 90)
      endif()
    endif()
    if(NOT BUILD_TESTING OR NOT GLIDEPATH_QEMU_SYSTEM_ARM)
      continue()
    endif()
    # Against the original scenario's stream: the one-count change must be caught.
    set(expect)
    set(summary ${plan_dir}/sim/summary.json)
    if(plan_name STREQUAL "scurve_single_axis_plus_one_count")
      set(expect --expect-mismatch)
      set(summary ${CMAKE_CURRENT_BINARY_DIR}/plans/scurve_single_axis/sim/summary.json)
    endif()
    foreach(machine IN LISTS qemu_machines)
      set(test ${cpu}.qemu.${machine}.${image}.sim_hash)
      if(expect)
        set(test ${cpu}.qemu.${machine}.plan_firmware_rejects_one_count_change.sim_hash)
      endif()
      add_test(NAME ${test}
        COMMAND ${check_plan_stream} ${expect} ${GLIDEPATH_QEMU_SYSTEM_ARM} ${machine} $<TARGET_FILE:${image}>
                ${summary} ${GLIDEPATH_QEMU_ICOUNT})
      set_tests_properties(${test} PROPERTIES TIMEOUT 90)
    endforeach()
  endforeach()

  # A plan longer than the flash: long_program's plan.bin (63 KB, about three times the image's
  # flash; 180 s of motion, so that the runs stay short under QEMU) cut by `glidepath chunk` into
  # plan.chunks, which the plan_stream image reads from the host through semihosting, chunk by
  # chunk into a 1 KiB buffer (plan_firmware.cc with GLIDEPATH_PLAN_CHUNKS). Its stream must be
  # glidepath sim's, and the plan must be larger than the image's whole flash.
  set(plan_dir ${CMAKE_CURRENT_BINARY_DIR}/plans/long_program)
  plan_outputs(${CMAKE_CURRENT_SOURCE_DIR}/scenarios/long_program.json ${plan_dir})
  add_custom_command(OUTPUT ${plan_dir}/chunks/plan.chunks
    COMMAND ${GLIDEPATH_HOST_GLIDEPATH} chunk ${plan_dir}/plan/plan.bin -o ${plan_dir}/chunks > ${plan_dir}/chunk.log
    DEPENDS ${plan_dir}/plan/plan.bin ${GLIDEPATH_HOST_GLIDEPATH}
    COMMENT "glidepath chunk long_program")
  set(image plan_stream_long_program)
  glidepath_add_firmware(${image} SOURCES plan_firmware.cc periodic_tick.cc
    ${plan_dir}/plan/plan_capacity.h ${plan_dir}/chunks/plan.chunks ${plan_dir}/sim/summary.json)
  target_include_directories(${image} PRIVATE ${plan_dir}/plan)
  target_compile_definitions(${image} PRIVATE GLIDEPATH_PLAN_NAME="long_program"
    GLIDEPATH_PLAN_CHUNKS="${plan_dir}/chunks/plan.chunks")
  if(BUILD_TESTING AND GLIDEPATH_QEMU_SYSTEM_ARM)
    foreach(machine IN LISTS qemu_machines)
      set(test ${cpu}.qemu.${machine}.${image}.sim_hash)
      add_test(NAME ${test}
        COMMAND ${check_plan_stream} --longer-than-flash ${plan_dir}/plan/plan.bin ${GLIDEPATH_ARM_SIZE}
                ${GLIDEPATH_QEMU_SYSTEM_ARM} ${machine} $<TARGET_FILE:${image}> ${plan_dir}/sim/summary.json
                ${GLIDEPATH_QEMU_ICOUNT})
      set_tests_properties(${test} PROPERTIES TIMEOUT 90)
    endforeach()
  endif()
endif()

# The core as a library a firmware project takes in: out_of_tree/ (its own CMakeLists.txt) built
# against the installed package (find_package(glidepath COMPONENTS core)) and, apart, against the
# source tree (add_subdirectory, the core alone), then run with camera_slider's plan.h and
# compared with glidepath sim's stream. Cortex-M4 only: one CPU proves the package.
if(GLIDEPATH_HOST_GLIDEPATH AND BUILD_TESTING AND GLIDEPATH_QEMU_SYSTEM_ARM AND cpu STREQUAL "cortex-m4")
  set(plan_dir ${CMAKE_CURRENT_BINARY_DIR}/plans/camera_slider)
  foreach(mode package source)
    set(test ${cpu}.installed_core.${mode}.plan_firmware_camera_slider.sim_hash)
    add_test(NAME ${test}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_installed_core.sh --${mode} ${PROJECT_BINARY_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/out_of_tree_${mode} ${plan_dir}/plan ${plan_dir}/sim/summary.json
              ${GLIDEPATH_QEMU_SYSTEM_ARM} ${mps2_machine} ${GLIDEPATH_QEMU_ICOUNT})
    # The package test installs what the build made: it needs the plan firmware (and so the
    # core and the plan) built, which ctest runs after.
    set_tests_properties(${test} PROPERTIES TIMEOUT 300)
  endforeach()
endif()
