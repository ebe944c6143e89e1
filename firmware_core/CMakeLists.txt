# firmware_core: one static library from every stage folder (<stage>/include and <stage>/*.cc).
add_library(glidepath_core STATIC)
add_library(glidepath::core ALIAS glidepath_core)

# The house rules, as compiler flags: warnings are errors; no exceptions, no RTTI.
add_library(glidepath_core_rules INTERFACE)
target_compile_options(glidepath_core_rules INTERFACE
  -Wall -Wextra -Wconversion -Wsign-conversion -Wshadow -Werror -fno-exceptions -fno-rtti)

file(GLOB stage_include_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/include)
foreach(include_dir IN LISTS stage_include_dirs)
  get_filename_component(stage_dir ${include_dir} DIRECTORY)
  target_include_directories(glidepath_core PUBLIC ${include_dir})
  file(GLOB stage_sources CONFIGURE_DEPENDS ${stage_dir}/*.cc)
  target_sources(glidepath_core PRIVATE ${stage_sources})
endforeach()
target_link_libraries(glidepath_core PRIVATE glidepath_core_rules)
target_compile_features(glidepath_core PUBLIC cxx_std_17)
