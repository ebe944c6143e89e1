# common: what both host_sim and drivers build on, and nothing else: InputError, the one error
# type for bad outside input. Dependency-free (the C++ standard library only).
add_library(glidepath_input_error STATIC input_error.cc)
add_library(glidepath::input_error ALIAS glidepath_input_error)
target_include_directories(glidepath_input_error PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(glidepath_input_error PRIVATE -Wall -Wextra -Werror)
