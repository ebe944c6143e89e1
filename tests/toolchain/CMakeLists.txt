# Host twins of the bare-metal checks in toolchain/baremetal: the same code on the host (and on
# aarch64 under qemu-aarch64) must give the same results as on Cortex-M.
glidepath_add_gtest(toolchain_tests SOURCES stream_program_test.cc LIBS glidepath::core)
target_include_directories(toolchain_tests PRIVATE ${PROJECT_SOURCE_DIR}/toolchain/baremetal)
target_compile_options(toolchain_tests PRIVATE -Wconversion -Wsign-conversion)
