# The layering, as the build sees it: compiled with exactly the include path that the scenario
# stage gets (glidepath_host_scenario and what it links), a file that includes a scenario header
# compiles, and one that includes a driver header does not (so the rule cannot rot silently).
set(scenario_includes "$<TARGET_PROPERTY:glidepath_host_scenario,INCLUDE_DIRECTORIES>")
add_test(NAME layering.scenario_cannot_include_a_driver_header
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh ${CMAKE_CXX_COMPILER}
          ${CMAKE_CURRENT_SOURCE_DIR}/allowed.cc ${CMAKE_CURRENT_SOURCE_DIR}/forbidden.cc
          "$<JOIN:${scenario_includes},;>"
  COMMAND_EXPAND_LISTS)
