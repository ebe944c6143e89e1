# Cross toolchain for bare-metal Cortex-M with Debian's arm-none-eabi-gcc and newlib.
# GLIDEPATH_ARM_CPU selects the core: cortex-m4 (hard-float ABI off: the core uses no FPU) or
# cortex-m0plus (ARMv6-M: no divide, no 64-bit multiply instruction).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(GLIDEPATH_ARM_CPU "cortex-m4" CACHE STRING "Cortex-M CPU to build for (cortex-m4, cortex-m0plus, cortex-m3)")
set_property(CACHE GLIDEPATH_ARM_CPU PROPERTY STRINGS cortex-m4 cortex-m0plus cortex-m3)

set(arm_flags "-mcpu=${GLIDEPATH_ARM_CPU} -mthumb -mfloat-abi=soft -ffunction-sections -fdata-sections")
set(CMAKE_C_FLAGS_INIT "${arm_flags}")
set(CMAKE_CXX_FLAGS_INIT "${arm_flags} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
