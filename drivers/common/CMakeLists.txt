# drivers/common: what the drivers share. InputError, the one error type for bad outside input,
# with the helpers of its messages (message_text.h: pointer tokens, numbers, the Q32.32 scale)
# and ReadInputFile, the one bounded reader of outside files, is its own dependency-free library,
# so that host_sim's readers use it too; MapNode, the checked JSON map reader, needs nlohmann-json.
add_library(glidepath_input_error STATIC input_error.cc input_file.cc message_text.cc)
add_library(glidepath::input_error ALIAS glidepath_input_error)
target_include_directories(glidepath_input_error PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(glidepath_input_error PRIVATE -Wall -Wextra -Werror)

if(nlohmann_json_FOUND)
  # ParseJsonText, the strict parser of every JSON reader (scenarios in host_sim, maps here).
  add_library(glidepath_strict_json STATIC strict_json.cc)
  add_library(glidepath::strict_json ALIAS glidepath_strict_json)
  target_include_directories(glidepath_strict_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(glidepath_strict_json PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(glidepath_strict_json PUBLIC glidepath::input_error nlohmann_json::nlohmann_json)

  add_library(glidepath_driver_common STATIC map_node.cc)
  add_library(glidepath::driver_common ALIAS glidepath_driver_common)
  target_include_directories(glidepath_driver_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(glidepath_driver_common PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(glidepath_driver_common PUBLIC glidepath::strict_json glidepath::core)
endif()
