# Unit tests of firmware_core, compiled under the core's own rules (-Wconversion -Werror, no RTTI
# is not applied: GoogleTest needs it).
file(GLOB core_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
glidepath_add_gtest(firmware_core_tests SOURCES ${core_test_sources} LIBS glidepath::core)
target_compile_options(firmware_core_tests PRIVATE -Wconversion -Wsign-conversion)
if(CMAKE_CROSSCOMPILING)
  target_compile_definitions(firmware_core_tests PRIVATE GLIDEPATH_TESTS_UNDER_EMULATION=1)
endif()
