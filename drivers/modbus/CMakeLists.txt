# drivers/modbus: glidepath_modbus, the Modbus master (libmodbus 3.1); off when libmodbus is missing.
if(PkgConfig_FOUND)
  pkg_check_modules(libmodbus IMPORTED_TARGET GLOBAL libmodbus>=3.1)
endif()
if(NOT libmodbus_FOUND)
  message(STATUS "drivers/modbus: libmodbus not found (Debian: libmodbus-dev): the Modbus driver is off")
  return()
endif()

add_library(glidepath_modbus STATIC
  drive_fault.cc link_budget.cc modbus_driver.cc modbus_link.cc modbus_map.cc register_codec.cc)
add_library(glidepath::modbus ALIAS glidepath_modbus)
target_include_directories(glidepath_modbus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(glidepath_modbus PRIVATE -Wall -Wextra -Wconversion -Werror)
target_link_libraries(glidepath_modbus PUBLIC glidepath::driver_common glidepath::core PRIVATE PkgConfig::libmodbus)
