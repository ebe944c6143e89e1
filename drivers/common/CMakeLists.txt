# drivers/common: what both drivers share: MapError and the JSON map reader (nlohmann-json).
add_library(glidepath_driver_common STATIC map_error.cc map_node.cc)
add_library(glidepath::driver_common ALIAS glidepath_driver_common)
target_include_directories(glidepath_driver_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(glidepath_driver_common PRIVATE -Wall -Wextra -Werror)
target_link_libraries(glidepath_driver_common PUBLIC nlohmann_json::nlohmann_json glidepath::core)
