# drivers/common: what the drivers share. MapNode, the checked JSON map reader, needs
# nlohmann-json; InputError is common/'s (below host_sim and drivers), forwarded by
# glidepath/drivers/input_error.h for the drivers' code.

if(nlohmann_json_FOUND)
  add_library(glidepath_driver_common STATIC map_node.cc)
  add_library(glidepath::driver_common ALIAS glidepath_driver_common)
  target_include_directories(glidepath_driver_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(glidepath_driver_common PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(glidepath_driver_common PUBLIC glidepath::strict_json glidepath::core)
endif()
