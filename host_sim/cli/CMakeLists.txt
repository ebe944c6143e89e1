# The `glidepath` command line: plan, sim, stream, length, compare, demo, run.
find_package(CLI11 CONFIG REQUIRED)
add_executable(glidepath main.cc commands.cc run_command.cc sim_setup.cc load_scenario.cc)
target_link_libraries(glidepath PRIVATE glidepath::host CLI11::CLI11)
target_compile_options(glidepath PRIVATE -Wall -Wextra -Werror)
# `glidepath demo` finds the examples in the source tree it was built from.
target_compile_definitions(glidepath PRIVATE GLIDEPATH_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/host_sim/examples")
