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

# Taken in by a firmware project (add_subdirectory or FetchContent), glidepath builds firmware_core
# alone: glidepath::core, no host tools, no bare-metal examples, no tests of its own.
if(PROJECT_IS_TOP_LEVEL)
  set(core_only_default OFF)
else()
  set(core_only_default ON)
endif()
option(GLIDEPATH_CORE_ONLY "Build firmware_core alone (glidepath::core)" ${core_only_default})

if(NOT GLIDEPATH_CORE_ONLY)
  include(CTest)
endif()

# glidepath_link_stages(PREFIX FOLDER STAGES TABLE): links each stage library PREFIX<stage> to the
# stages its TABLE entry ("stage:dep dep ...") names, so a stage that includes another's header
# without leave does not compile. A stage folder with no entry stops the configure: its
# dependencies must be written first. One rule for firmware_core/ and host_sim/.
function(glidepath_link_stages prefix folder stages table)
  foreach(stage IN LISTS stages)
    set(found OFF)
    foreach(entry IN LISTS table)
      string(REPLACE ":" ";" parts "${entry}")
      list(GET parts 0 name)
      if(NOT name STREQUAL stage)
        continue()
      endif()
      set(found ON)
      list(LENGTH parts n)
      if(n GREATER 1)
        list(GET parts 1 deps)
        string(REPLACE " " ";" deps "${deps}")
        foreach(dep IN LISTS deps)
          target_link_libraries(${prefix}${stage} PUBLIC ${prefix}${dep})
        endforeach()
      endif()
    endforeach()
    if(NOT found)
      message(FATAL_ERROR "${folder}/${stage}: not in the stage table of ${folder}/CMakeLists.txt; "
                          "write the stages it may use there")
    endif()
  endforeach()
endfunction()


add_subdirectory(firmware_core)
if(GLIDEPATH_CORE_ONLY)
  return()
endif()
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
