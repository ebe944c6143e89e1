# drivers: real devices behind the core's device interfaces; each turns itself off when its
# system library is missing, and never breaks the build of the core.
find_package(PkgConfig)

foreach(driver IN ITEMS modbus gpio)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${driver}/CMakeLists.txt)
    add_subdirectory(${driver})
  endif()
endforeach()
