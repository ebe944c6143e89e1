# The `glidepath` command line: plan, sim, stream, length, compare, demo, run, import, shaper.
find_package(CLI11 CONFIG REQUIRED)
# The commands as a library (tests reach RigMachine through it); only the CLI links the host
# stages and the driver rigs together.
add_library(glidepath_cli_commands STATIC commands.cc plan_temp_file.cc run_command.cc shaper_command.cc sim_setup.cc rig_machine.cc load_scenario.cc)
target_include_directories(glidepath_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(glidepath_cli_commands PUBLIC glidepath::host glidepath::driver_rig)
target_compile_options(glidepath_cli_commands PRIVATE -Wall -Wextra -Werror)
target_compile_definitions(glidepath_cli_commands PRIVATE GLIDEPATH_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/host_sim/examples")
add_executable(glidepath main.cc)
target_link_libraries(glidepath PRIVATE glidepath_cli_commands CLI11::CLI11)
target_compile_options(glidepath PRIVATE -Wall -Wextra -Werror)
# `glidepath demo` finds the examples in the source tree it was built from (GLIDEPATH_EXAMPLES_DIR above).
