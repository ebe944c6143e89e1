# common: what both host_sim and drivers build on, and nothing else: InputError, the one error
# type for bad outside input, with the helpers of its messages (message_text.h: JSON pointer
# tokens, numbers, the Q32.32 scale) and ReadInputFile, the one bounded reader of outside files
# (dependency-free: the C++ standard library only); and ParseJsonText, the strict JSON parser of
# scenarios and driver maps alike (nlohmann-json).
add_library(glidepath_input_error STATIC input_error.cc input_file.cc message_text.cc)
add_library(glidepath::input_error ALIAS glidepath_input_error)
target_include_directories(glidepath_input_error PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(glidepath_input_error PRIVATE -Wall -Wextra -Werror)

find_package(nlohmann_json 3 QUIET)
if(nlohmann_json_FOUND)
  add_library(glidepath_strict_json STATIC strict_json.cc)
  add_library(glidepath::strict_json ALIAS glidepath_strict_json)
  target_compile_options(glidepath_strict_json PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(glidepath_strict_json PUBLIC glidepath::input_error nlohmann_json::nlohmann_json)
endif()
