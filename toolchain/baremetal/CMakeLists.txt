# Bare-metal programs that link firmware_core for Cortex-M (see toolchain/README.md), the link
# check that keeps the heap, exceptions and floating point out, and their runs under QEMU.

# The board each CPU is built for: the linker script and the QEMU machines that boot the image.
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

# Reset, vector table, traps and the semihosting console, linked into every image.
add_library(glidepath_baremetal_runtime OBJECT startup.cc semihosting.cc)
target_link_libraries(glidepath_baremetal_runtime PRIVATE glidepath::core glidepath_core_rules)

# glidepath_add_firmware(NAME SOURCES ... [LIBS ...]): NAME.elf and NAME.map for this board,
# with newlib nano and rdimon semihosting, and our own startup instead of crt0.
function(glidepath_add_firmware name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:glidepath_baremetal_runtime>)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE
    -nostartfiles --specs=nano.specs --specs=rdimon.specs
    -L${CMAKE_CURRENT_FUNCTION_LIST_DIR}/ld -T${board_script}
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map -Wl,--cref)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS
    ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/ld/${board_script} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/ld/sections.ld)
endfunction()

glidepath_add_firmware(core_selftest SOURCES core_selftest.cc LIBS glidepath::core glidepath_core_rules)
# The instruction counter's check against a loop of known length (MPS2 boards only: it needs
# the CMSDK timer).
glidepath_add_firmware(icount_calibration SOURCES icount_calibration.cc instruction_counter.cc)
target_link_libraries(icount_calibration PRIVATE glidepath_core_rules)

# The negative test's image: breaks the rules on purpose (no -Werror rules either).
glidepath_add_firmware(rule_breaker SOURCES bad_object.cc LIBS glidepath::core)

if(NOT BUILD_TESTING)
  return()
endif()

find_program(GLIDEPATH_ARM_NM NAMES arm-none-eabi-nm REQUIRED)
find_program(GLIDEPATH_ARM_SIZE NAMES arm-none-eabi-size REQUIRED)
find_program(GLIDEPATH_QEMU_SYSTEM_ARM NAMES qemu-system-arm)
set(check_link ${CMAKE_CURRENT_SOURCE_DIR}/check_link.sh)
set(run_qemu ${CMAKE_CURRENT_SOURCE_DIR}/run_qemu.sh)
set(cpu ${GLIDEPATH_ARM_CPU})

add_test(NAME ${cpu}.link_check.core_selftest
  COMMAND ${check_link} --nm ${GLIDEPATH_ARM_NM} --elf $<TARGET_FILE:core_selftest>
          --map $<TARGET_FILE_DIR:core_selftest>/core_selftest.map
          --size ${GLIDEPATH_ARM_SIZE} --archive $<TARGET_FILE:glidepath::core>)
add_test(NAME ${cpu}.link_check.rejects_rule_breaker
  COMMAND ${check_link} --nm ${GLIDEPATH_ARM_NM} --elf $<TARGET_FILE:rule_breaker>
          --expect-reject heap,new-delete,float)

if(NOT GLIDEPATH_QEMU_SYSTEM_ARM)
  message(WARNING "qemu-system-arm not found: the ${cpu} images are built but not run")
  return()
endif()
# QEMU options under which the instruction counter is exact (see instruction_counter.h).
set(GLIDEPATH_QEMU_ICOUNT -icount shift=3,align=off,sleep=off)
list(GET qemu_machines 0 mps2_machine)
add_test(NAME ${cpu}.qemu.${mps2_machine}.icount_calibration
  COMMAND ${run_qemu} ${GLIDEPATH_QEMU_SYSTEM_ARM} ${mps2_machine} $<TARGET_FILE:icount_calibration>
          "^icount calibration: exact" 60 ${GLIDEPATH_QEMU_ICOUNT})
set_tests_properties(${cpu}.qemu.${mps2_machine}.icount_calibration PROPERTIES TIMEOUT 90)

foreach(machine IN LISTS qemu_machines)
  add_test(NAME ${cpu}.qemu.${machine}.core_selftest
    COMMAND ${run_qemu} ${GLIDEPATH_QEMU_SYSTEM_ARM} ${machine} $<TARGET_FILE:core_selftest>
            "^core selftest: [0-9]+ of [0-9]+ checks passed, all ok" 60)
  set_tests_properties(${cpu}.qemu.${machine}.core_selftest PROPERTIES TIMEOUT 90)
endforeach()
