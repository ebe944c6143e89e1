# drivers: real devices behind the core's device interfaces; each turns itself off when its
# system library is missing, and never breaks the build of the core.
find_package(PkgConfig)

# Both drivers read their maps with nlohmann-json, through drivers/common (whose InputError is
# built in any case: host_sim needs it).
find_package(nlohmann_json 3 QUIET)
add_subdirectory(common)
if(NOT nlohmann_json_FOUND)
  message(STATUS "drivers: nlohmann-json not found (Debian: nlohmann-json3-dev): Modbus and GPIO drivers are off")
  return()
endif()

foreach(driver IN ITEMS modbus gpio)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${driver}/CMakeLists.txt)
    add_subdirectory(${driver})
  endif()
endforeach()

# The HardwareRig of `glidepath run`, over whichever drivers were built.
add_subdirectory(rig)
