# A firmware project of its own, outside glidepath's tree: one Cortex-M image that runs a plan.h
# through glidepath::core. It takes the core either from the installed package
# (find_package(glidepath REQUIRED COMPONENTS core), the default: CMAKE_PREFIX_PATH names the
# prefix) or from glidepath's source tree (-DGLIDEPATH_SOURCE_DIR=..., add_subdirectory, which
# builds the core alone). toolchain/baremetal/check_installed_core.sh builds and runs it.
#
#   GLIDEPATH_PLAN_DIR   folder with plan.h (glidepath plan) and plan_capacity.h
#   GLIDEPATH_BOARD_DIR  the board's startup, semihosting console and linker scripts (here
#                        glidepath's toolchain/baremetal; a real firmware brings its own)
cmake_minimum_required(VERSION 3.25)
project(out_of_tree_firmware LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(GLIDEPATH_PLAN_DIR "" CACHE PATH "folder holding plan.h and plan_capacity.h")
set(GLIDEPATH_BOARD_DIR "" CACHE PATH "folder holding startup.cc, semihosting.cc and ld/")
set(GLIDEPATH_SOURCE_DIR "" CACHE PATH "glidepath's source tree (empty: the installed package)")
foreach(required GLIDEPATH_PLAN_DIR GLIDEPATH_BOARD_DIR)
  if(NOT IS_DIRECTORY "${${required}}")
    message(FATAL_ERROR "set ${required} to a folder (now: '${${required}}')")
  endif()
endforeach()

if(GLIDEPATH_SOURCE_DIR)
  add_subdirectory(${GLIDEPATH_SOURCE_DIR} glidepath)
else()
  find_package(glidepath 0.1 REQUIRED COMPONENTS core)
  message(STATUS "glidepath ${glidepath_VERSION}: core for ${glidepath_CORE_ARM_CPU} (${glidepath_CORE_TARGET_FLAGS})")
endif()

add_executable(firmware firmware.cc ${GLIDEPATH_BOARD_DIR}/startup.cc ${GLIDEPATH_BOARD_DIR}/semihosting.cc)
set_target_properties(firmware PROPERTIES SUFFIX ".elf")
target_include_directories(firmware PRIVATE ${GLIDEPATH_PLAN_DIR} ${GLIDEPATH_BOARD_DIR})
target_link_libraries(firmware PRIVATE glidepath::core)
target_compile_options(firmware PRIVATE -Wall -Wextra -Wconversion -Werror)
if(GLIDEPATH_ARM_CPU STREQUAL "cortex-m4")
  set(board_script mps2_an386.ld)
else()
  set(board_script armv6m.ld)
endif()
target_link_options(firmware PRIVATE -nostartfiles --specs=nano.specs --specs=rdimon.specs
                    -L${GLIDEPATH_BOARD_DIR}/ld -T${board_script})
