# End-to-end tests of the `glidepath` binary: exit status, the error line, no partial outputs.
glidepath_add_gtest(cli_tests SOURCES cli_test.cc LIBS glidepath::host)
add_dependencies(cli_tests glidepath)
# The tests start the binary through the shell; a cross build's binary needs its emulator there
# (qemu-user does not follow exec into another architecture's program).
set(cli_command "$<TARGET_FILE:glidepath>")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " cli_emulator)
  set(cli_command "${cli_emulator} $<TARGET_FILE:glidepath>")
endif()
target_compile_definitions(cli_tests PRIVATE
  GLIDEPATH_CLI="${cli_command}"
  GLIDEPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GLIDEPATH_BINARY_DIR="${PROJECT_BINARY_DIR}")
