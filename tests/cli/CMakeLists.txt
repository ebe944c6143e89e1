# End-to-end tests of the `glidepath` binary: exit status, the error line, no partial outputs;
# every example and every fault through `sim`; `--realtime` and `run` against the virtual clock.

# Running the binary from a test (tests/drivers uses it too). The tests start it through the
# shell; a cross build's binary needs its emulator there (qemu-user does not follow exec into
# another architecture's program).
add_library(glidepath_cli_runner STATIC cli_runner.cc)
target_include_directories(glidepath_cli_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(glidepath_cli_runner PUBLIC GTest::gtest)
target_compile_options(glidepath_cli_runner PRIVATE -Wall -Wextra -Werror)
add_dependencies(glidepath_cli_runner glidepath)
set(cli_command "$<TARGET_FILE:glidepath>")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " cli_emulator)
  set(cli_command "${cli_emulator} $<TARGET_FILE:glidepath>")
endif()
target_compile_definitions(glidepath_cli_runner PRIVATE
  GLIDEPATH_CLI="${cli_command}" GLIDEPATH_BINARY_DIR="${PROJECT_BINARY_DIR}")

# Each suite would be killed by ctest rather than hang (the runner also kills a hung binary).
glidepath_add_gtest(cli_tests SOURCES cli_test.cc hard_curves_cli_test.cc shaper_cli_test.cc LIBS glidepath::host glidepath_cli_runner TIMEOUT 300)
glidepath_add_gtest(sim_cli_tests SOURCES sim_examples_test.cc sim_faults_test.cc sim_checks.cc
  LIBS glidepath::host glidepath_cli_runner TIMEOUT 300)
target_compile_definitions(sim_cli_tests PRIVATE GLIDEPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
glidepath_add_gtest(realtime_cli_tests SOURCES realtime_test.cc one_loop_test.cc
  LIBS glidepath::host glidepath_cli_runner TIMEOUT 300)
if(CMAKE_CROSSCOMPILING)
  target_compile_definitions(realtime_cli_tests PRIVATE GLIDEPATH_TESTS_UNDER_EMULATION=1)
endif()
# Hostile runs, each with the child's peak RSS and wall time: endless and special files, huge
# inputs, two runs into one directory, full disks and stdout, control characters, bad flags.
# Native only: their wall-time and memory bounds are the machine's, and under qemu-user they
# measure the emulator (a 64 MiB read alone ran past the 60 s bound under qemu-aarch64).
if(NOT CMAKE_CROSSCOMPILING)
  glidepath_add_gtest(hostile_cli_tests SOURCES hostile_test.cc LIBS glidepath::host glidepath_cli_runner TIMEOUT 600)
endif()
