# End-to-end tests of the `glidepath` binary: exit status, the error line, no partial outputs.
glidepath_add_gtest(cli_tests SOURCES cli_test.cc LIBS glidepath::host)
add_dependencies(cli_tests glidepath)
target_compile_definitions(cli_tests PRIVATE
  GLIDEPATH_CLI="$<TARGET_FILE:glidepath>"
  GLIDEPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GLIDEPATH_BINARY_DIR="${PROJECT_BINARY_DIR}")
