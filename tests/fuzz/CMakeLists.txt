# tests/fuzz: libFuzzer targets for everything that reads outside input, and their replay tests.
# Every build compiles each target's entry point into a `<name>_replay` program that feeds it the
# seed corpus and the saved regressions once (ctest: fuzz.replay.<name>), so GCC builds, the asan
# stage and qemu keep them passing. With GLIDEPATH_FUZZ=ON under clang (the `fuzz` preset) each
# also becomes a libFuzzer executable `<name>_fuzz`; tests/fuzz/run.sh builds and runs those.
option(GLIDEPATH_FUZZ "Build the libFuzzer targets (clang, with -fsanitize=fuzzer-no-link)" OFF)

if(GLIDEPATH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GLIDEPATH_FUZZ needs clang (use the `fuzz` preset), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # The libraries under test must carry the coverage instrumentation libFuzzer steers by.
  if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*fuzzer-no-link")
    message(FATAL_ERROR "GLIDEPATH_FUZZ needs -fsanitize=fuzzer-no-link in CMAKE_CXX_FLAGS (use the `fuzz` preset)")
  endif()
endif()

# glidepath_add_fuzz_target(NAME SOURCES ... LIBS ...): NAME_replay (always) and NAME_fuzz
# (GLIDEPATH_FUZZ). Seeds live in corpus/NAME, minimized crashers in regressions/NAME.
function(glidepath_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name}_replay replay_main.cc ${ARG_SOURCES})
  target_link_libraries(${name}_replay PRIVATE ${ARG_LIBS})
  target_compile_options(${name}_replay PRIVATE -Wall -Wextra -Werror)
  add_test(NAME fuzz.replay.${name}
           COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS fuzz_replay)
  if(GLIDEPATH_FUZZ)
    add_executable(${name}_fuzz ${ARG_SOURCES})
    target_link_libraries(${name}_fuzz PRIVATE ${ARG_LIBS})
    target_compile_options(${name}_fuzz PRIVATE -Wall -Wextra -Werror)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

glidepath_add_fuzz_target(scenario SOURCES scenario_fuzz.cc LIBS glidepath::host)

# The drivers' map readers, when the drivers are built (they need libmodbus and libgpiod).
if(TARGET glidepath_modbus)
  glidepath_add_fuzz_target(modbus_map SOURCES modbus_map_fuzz.cc LIBS glidepath::modbus PkgConfig::libmodbus)
endif()
if(TARGET glidepath_gpio)
  glidepath_add_fuzz_target(gpio_map SOURCES gpio_map_fuzz.cc LIBS glidepath::gpio)
endif()

# The Modbus driver against a scripted drive over real libmodbus TCP (threads: the server).
if(TARGET glidepath_modbus)
  find_package(Threads REQUIRED)
  glidepath_add_fuzz_target(modbus_reply SOURCES modbus_reply_fuzz.cc scripted_modbus_server.cc
                            LIBS glidepath::modbus Threads::Threads)
endif()

add_test(NAME fuzz.corpus_size
         COMMAND ${CMAKE_COMMAND} -DFUZZ_DIR=${CMAKE_CURRENT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_corpus_size.cmake)

# The core's plan loader and runtime: firmware code, so only the core library. ChunkStream is a
# polymorphic class the core defines, and the core has no RTTI, so its typeinfo exists nowhere:
# UBSan's vptr check, which needs it, is left out of the file that calls it.
glidepath_add_fuzz_target(plan SOURCES plan_fuzz.cc LIBS glidepath::core)
set_source_files_properties(plan_fuzz.cc PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
