# host_sim: the host side, one library from every stage folder plus the `glidepath` CLI.
add_library(glidepath_host STATIC)
add_library(glidepath::host ALIAS glidepath_host)
target_compile_options(glidepath_host PRIVATE -Wall -Wextra -Werror)

file(GLOB stage_include_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/include)
foreach(include_dir IN LISTS stage_include_dirs)
  get_filename_component(stage_dir ${include_dir} DIRECTORY)
  target_include_directories(glidepath_host PUBLIC ${include_dir})
  file(GLOB stage_sources CONFIGURE_DEPENDS ${stage_dir}/*.cc)
  target_sources(glidepath_host PRIVATE ${stage_sources})
endforeach()
target_link_libraries(glidepath_host PUBLIC glidepath::core)

# Every reader (scenario, plan blob, faults, plant settings) throws the drivers' InputError, and
# the scenario is parsed by the strict parser the driver maps use.
target_link_libraries(glidepath_host PUBLIC glidepath::input_error glidepath::strict_json)

# nlohmann-json for the scenario reader, ParsePath, the sim's faults and plant settings, the
# length/compare reports and the outputs; GSL for the QAGS arc-length oracle.
find_package(nlohmann_json 3 REQUIRED)
find_package(GSL REQUIRED)
target_link_libraries(glidepath_host PUBLIC nlohmann_json::nlohmann_json GSL::gsl)

# run: `glidepath run` drives the real machine through the drivers' HardwareRig.
target_link_libraries(glidepath_host PUBLIC glidepath::driver_rig)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
