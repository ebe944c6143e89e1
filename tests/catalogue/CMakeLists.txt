# The catalogue of bad input and faults (tests/README.md) names only tests that exist. It names
# the drivers' tests too, so it is checked where both drivers are built.
if(TARGET PkgConfig::libmodbus AND TARGET PkgConfig::libgpiod)
  add_test(NAME catalogue.names_only_real_tests
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_catalogue.sh ${PROJECT_SOURCE_DIR}/tests/README.md ${CMAKE_BINARY_DIR})
else()
  message(STATUS "tests/catalogue: a driver is off, so the catalogue's names are not checked")
endif()
