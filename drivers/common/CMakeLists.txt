# drivers/common: what the drivers share. InputError, the one error type for bad outside input,
# and ReadInputFile, the one bounded reader of outside files, are their own dependency-free
# library, so that host_sim's readers use them too; MapNode, the
# checked JSON map reader, needs nlohmann-json.
add_library(glidepath_input_error STATIC input_error.cc input_file.cc)
add_library(glidepath::input_error ALIAS glidepath_input_error)
target_include_directories(glidepath_input_error PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(glidepath_input_error PRIVATE -Wall -Wextra -Werror)

if(nlohmann_json_FOUND)
  add_library(glidepath_driver_common STATIC map_node.cc)
  add_library(glidepath::driver_common ALIAS glidepath_driver_common)
  target_include_directories(glidepath_driver_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(glidepath_driver_common PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(glidepath_driver_common PUBLIC glidepath::input_error nlohmann_json::nlohmann_json glidepath::core)
endif()
