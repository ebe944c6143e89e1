# drivers/rig: glidepath_driver_rig, the HardwareRig behind `glidepath run --driver`, over the
# drivers this build has. The sources are an object library so that tests can link them against
# the libgpiod test double.
add_library(glidepath_driver_rig_objects OBJECT axis_order.cc hardware_rig.cc)
target_include_directories(glidepath_driver_rig_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(glidepath_driver_rig_objects PRIVATE -Wall -Wextra -Wconversion -Werror)
target_link_libraries(glidepath_driver_rig_objects PUBLIC glidepath::driver_common glidepath::core)
if(TARGET glidepath_modbus)
  target_sources(glidepath_driver_rig_objects PRIVATE modbus_rig.cc)
  target_compile_definitions(glidepath_driver_rig_objects PRIVATE GLIDEPATH_HAVE_MODBUS=1)
  target_link_libraries(glidepath_driver_rig_objects PUBLIC glidepath::modbus)
endif()
if(TARGET glidepath_gpio_objects)
  target_sources(glidepath_driver_rig_objects PRIVATE gpio_rig.cc)
  target_compile_definitions(glidepath_driver_rig_objects PRIVATE GLIDEPATH_HAVE_GPIO=1)
  target_link_libraries(glidepath_driver_rig_objects PUBLIC glidepath_gpio_objects)
endif()

add_library(glidepath_driver_rig STATIC)
add_library(glidepath::driver_rig ALIAS glidepath_driver_rig)
target_link_libraries(glidepath_driver_rig PUBLIC glidepath_driver_rig_objects)
if(TARGET glidepath_gpio)
  target_link_libraries(glidepath_driver_rig PUBLIC glidepath::gpio)  # the objects, with libgpiod
endif()
