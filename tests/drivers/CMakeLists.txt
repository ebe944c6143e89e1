# tests/drivers: the Modbus driver against real libmodbus servers, the GPIO driver against a
# libgpiod test double. Each suite is built only when its driver is.
if(TARGET glidepath_modbus)
  # The fake drive (a real libmodbus server) and the scripted streams; tests/bench uses them too.
  add_library(glidepath_fake_modbus_drive STATIC fake_modbus_drive.cc setpoint_script.cc)
  target_include_directories(glidepath_fake_modbus_drive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(glidepath_fake_modbus_drive PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(glidepath_fake_modbus_drive PUBLIC glidepath::modbus PkgConfig::libmodbus util)
  glidepath_add_gtest(drivers_modbus_tests
    SOURCES modbus_map_test.cc modbus_codec_test.cc modbus_e2e_test.cc modbus_fault_test.cc
    LIBS glidepath_fake_modbus_drive)
  target_compile_definitions(drivers_modbus_tests PRIVATE GLIDEPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "tests/drivers: the Modbus driver is off, so are its tests")
endif()

if(TARGET glidepath_gpio_objects)
  # The libgpiod test double stands in for the real library: the driver's objects link to it.
  add_library(fake_gpiod STATIC fake_gpiod.cc)
  target_include_directories(fake_gpiod PUBLIC ${libgpiod_INCLUDE_DIRS})
  target_compile_options(fake_gpiod PRIVATE -Wall -Wextra -Werror)
  glidepath_add_gtest(drivers_gpio_tests
    SOURCES gpio_map_test.cc gpio_driver_test.cc setpoint_script.cc
    LIBS glidepath_gpio_objects fake_gpiod)
  target_compile_definitions(drivers_gpio_tests PRIVATE GLIDEPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "tests/drivers: the GPIO driver is off, so are its tests")
endif()

if(TARGET glidepath_modbus AND TARGET glidepath_gpio_objects)
  # The rig's objects, with the GPIO driver's, against the libgpiod test double.
  glidepath_add_gtest(drivers_rig_tests
    SOURCES rig_test.cc
    LIBS glidepath_driver_rig_objects glidepath_gpio_objects fake_gpiod glidepath_fake_modbus_drive)
  target_compile_definitions(drivers_rig_tests PRIVATE GLIDEPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(TARGET glidepath_modbus AND TARGET glidepath_cli_commands)
  # The runtime loop over test rigs and the fake Modbus drive, through the CLI's RigMachine.
  glidepath_add_gtest(drivers_run_tests SOURCES hardware_run_test.cc LIBS glidepath_cli_commands glidepath_fake_modbus_drive)
endif()

if(TARGET glidepath_modbus AND TARGET glidepath)
  # The `glidepath run` binary against fake drives served from the test process (run through
  # tests/cli's runner).
  glidepath_add_gtest(drivers_cli_tests SOURCES run_cli_test.cc LIBS glidepath_fake_modbus_drive glidepath_cli_runner
    TIMEOUT 300)
endif()
