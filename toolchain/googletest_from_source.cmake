# GoogleTest for cross builds: Debian ships GoogleTest libraries only for the host, so a cross
# build compiles them from the sources of Debian's `googletest` package, for its own target, and
# offers the same GTest:: targets that find_package(GTest) gives a host build.
set(GLIDEPATH_GOOGLETEST_SOURCE_DIR /usr/src/googletest CACHE PATH
    "GoogleTest sources to build for a cross target (Debian's googletest package)")
if(NOT EXISTS ${GLIDEPATH_GOOGLETEST_SOURCE_DIR}/CMakeLists.txt)
  message(FATAL_ERROR "No GoogleTest sources in ${GLIDEPATH_GOOGLETEST_SOURCE_DIR}: "
                      "install Debian's googletest package (./toolchain/dev does).")
endif()

set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
add_subdirectory(${GLIDEPATH_GOOGLETEST_SOURCE_DIR} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL SYSTEM)

foreach(lib IN ITEMS gtest gtest_main gmock gmock_main)
  if(NOT TARGET GTest::${lib})
    add_library(GTest::${lib} ALIAS ${lib})
  endif()
endforeach()
set(GTest_FOUND TRUE)
