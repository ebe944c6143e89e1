# glidepath: a fixed-point trajectory runtime. The core builds everywhere; the host side only on hosts.
cmake_minimum_required(VERSION 3.25)
project(glidepath VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Determinism: the same plan must give the same bytes on every machine, so no FMA contraction
# and no fast-math anywhere (aarch64 GCC contracts by default).
add_compile_options(-ffp-contract=off -fno-fast-math)

# Bare-metal targets (arm-none-eabi) build the core and the firmware examples only.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(GLIDEPATH_BARE_METAL ON)
else()
  set(GLIDEPATH_BARE_METAL OFF)
endif()

include(CTest)

add_subdirectory(firmware_core)
if(GLIDEPATH_BARE_METAL)
  add_subdirectory(toolchain/baremetal)
else()
  add_subdirectory(common)
  add_subdirectory(drivers)
  add_subdirectory(host_sim)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
endif()
