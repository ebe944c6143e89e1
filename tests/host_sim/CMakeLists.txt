# Unit and end-to-end tests of host_sim: every *_test.cc here is one suite in host_sim_tests.
file(GLOB host_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(host_test_sources)
  # The CLI's commands too: FlatMemory runs `sim` and `import` in a child to measure them.
  glidepath_add_gtest(host_sim_tests SOURCES ${host_test_sources} LIBS glidepath::host glidepath_cli_commands)
  target_compile_definitions(host_sim_tests PRIVATE
    GLIDEPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GLIDEPATH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # ChunkStream is a polymorphic class of the core, which has no RTTI: no typeinfo for UBSan's
  # vptr check to compare with, so that check is left out of the file that uses it.
  set_source_files_properties(plan_chunks_test.cc PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
  if(CMAKE_CROSSCOMPILING)
    target_compile_definitions(host_sim_tests PRIVATE GLIDEPATH_TESTS_UNDER_EMULATION=1)
  endif()
endif()
