# host_sim: one static library per stage folder (glidepath_host_<stage>, from <stage>/include
# and <stage>/*.cc, globbed, so that a new file in a folder is picked up), each linking only the
# stages the table below names: a stage that includes another's header without being allowed
# to fails to compile (the include path is not there). glidepath_host is all of them; the CLI
# (cli/) alone links them with the drivers' rigs.
#
# THE dependency list of the host stages (host_sim/README.md shows the same table). Every stage
# may also use firmware_core, common/ (InputError) and the system libraries (nlohmann-json,
# GSL); none may use drivers/.
set(glidepath_host_stage_deps
  "fakes:"
  "geometry:"
  "profiles:arclength geometry"
  "scenario:geometry keyframes profiles shaping"
  "keyframes:arclength geometry profiles scenario"
  "gcode:geometry profiles scenario"
  "arclength:geometry"
  "reference:arclength geometry profiles"
  "shaping:arclength geometry profiles reference"
  "certifier:planner"
  "planner:arclength certifier geometry profiles reference scenario shaping sim"
  "sim:fakes planner scenario"
  "run:sim"
  "output:certifier fakes planner scenario sim"
)

find_package(nlohmann_json 3 REQUIRED)
find_package(GSL REQUIRED)

file(GLOB stage_include_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/include)
set(glidepath_host_stages "")
foreach(include_dir IN LISTS stage_include_dirs)
  get_filename_component(stage_dir ${include_dir} DIRECTORY)
  get_filename_component(stage ${stage_dir} NAME)
  file(GLOB stage_sources CONFIGURE_DEPENDS ${stage_dir}/*.cc)
  add_library(glidepath_host_${stage} STATIC ${stage_sources})
  target_include_directories(glidepath_host_${stage} PUBLIC ${include_dir})
  target_compile_options(glidepath_host_${stage} PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(glidepath_host_${stage} PUBLIC glidepath::core glidepath::input_error glidepath::strict_json
                        nlohmann_json::nlohmann_json GSL::gsl)
  list(APPEND glidepath_host_stages ${stage})
endforeach()

glidepath_link_stages(glidepath_host_ host_sim "${glidepath_host_stages}" "${glidepath_host_stage_deps}")

add_library(glidepath_host INTERFACE)
add_library(glidepath::host ALIAS glidepath_host)
foreach(stage IN LISTS glidepath_host_stages)
  target_link_libraries(glidepath_host INTERFACE glidepath_host_${stage})
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
