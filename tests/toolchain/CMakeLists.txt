# Host twins of the bare-metal checks in toolchain/baremetal: the same code on the host (and on
# aarch64 under qemu-aarch64) must give the same results as on Cortex-M.
glidepath_add_gtest(toolchain_tests SOURCES stream_program_test.cc LIBS glidepath::core)
target_include_directories(toolchain_tests PRIVATE ${PROJECT_SOURCE_DIR}/toolchain/baremetal)
target_compile_options(toolchain_tests PRIVATE -Wconversion -Wsign-conversion)

# A cross build's `glidepath plan` (under its emulator) must write the same plan.bin, byte for
# byte, as the x86-64 host's, and stream it to the same hash (glidepath stream): GLIDEPATH_HOST_GLIDEPATH names the host binary (./toolchain/dev
# passes the release build's).
if(CMAKE_CROSSCOMPILING)
  set(GLIDEPATH_HOST_GLIDEPATH "" CACHE FILEPATH
      "The x86-64 host's glidepath executable (build/release/host_sim/cli/glidepath), for the plan.bin identity tests; empty: skipped")
  if(NOT GLIDEPATH_HOST_GLIDEPATH)
    message(STATUS "plan.bin identity tests skipped: GLIDEPATH_HOST_GLIDEPATH is not set (pass the release "
                   "build's host_sim/cli/glidepath, as ./toolchain/dev does)")
  elseif(NOT EXISTS "${GLIDEPATH_HOST_GLIDEPATH}")
    message(FATAL_ERROR "GLIDEPATH_HOST_GLIDEPATH=${GLIDEPATH_HOST_GLIDEPATH} does not exist: build the release "
                        "preset first (cmake --build --preset release --target glidepath), or leave it empty")
  else()
    file(GLOB example_scenarios ${PROJECT_SOURCE_DIR}/host_sim/examples/*.json
                                ${PROJECT_SOURCE_DIR}/toolchain/baremetal/scenarios/*.json)
    foreach(scenario IN LISTS example_scenarios)
      get_filename_component(example ${scenario} NAME_WE)
      add_test(NAME toolchain.plan_bin_identical.${example}
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plan_bin_identical.sh ${CMAKE_CURRENT_BINARY_DIR}/plan_bin_identical/${example}
                ${scenario} ${GLIDEPATH_HOST_GLIDEPATH} -- ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:glidepath>)
      set_tests_properties(toolchain.plan_bin_identical.${example} PROPERTIES TIMEOUT 120)
    endforeach()
  endif()
endif()
