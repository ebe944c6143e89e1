# drivers/gpio: glidepath_gpio over libgpiod 1.6 (the v1 API); off when libgpiod is missing.
# The sources are an object library, so that the tests can link them against a libgpiod test
# double instead of the real library.
if(PkgConfig_FOUND)
  pkg_check_modules(libgpiod IMPORTED_TARGET GLOBAL "libgpiod>=1.5" "libgpiod<2")
endif()
if(NOT libgpiod_FOUND)
  message(STATUS "drivers/gpio: libgpiod 1.x not found (Debian 12: libgpiod-dev): the GPIO driver is off")
  return()
endif()

add_library(glidepath_gpio_objects OBJECT gpio_driver.cc gpio_lines.cc gpio_map.cc)
target_include_directories(glidepath_gpio_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${libgpiod_INCLUDE_DIRS})
target_compile_options(glidepath_gpio_objects PRIVATE -Wall -Wextra -Wconversion -Werror)
target_link_libraries(glidepath_gpio_objects PUBLIC glidepath::driver_common glidepath::core)

add_library(glidepath_gpio STATIC)
add_library(glidepath::gpio ALIAS glidepath_gpio)
target_link_libraries(glidepath_gpio PUBLIC glidepath_gpio_objects PRIVATE PkgConfig::libgpiod)
