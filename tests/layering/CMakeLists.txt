# The layering, as the build sees it: compiled with exactly the include path that the scenario
# stage gets (glidepath_host_scenario and what it links), a file that includes a scenario header
# compiles, and one that includes a driver header does not (so the rule cannot rot silently).
set(scenario_includes "$<TARGET_PROPERTY:glidepath_host_scenario,INCLUDE_DIRECTORIES>")
add_test(NAME layering.scenario_cannot_include_a_driver_header
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh ${CMAKE_CXX_COMPILER}
          ${CMAKE_CURRENT_SOURCE_DIR}/allowed.cc ${CMAKE_CURRENT_SOURCE_DIR}/forbidden.cc
          "$<JOIN:${scenario_includes},;>"
  COMMAND_EXPAND_LISTS)

# The same for firmware_core (glidepath_core_<stage> and what it links, from the table in
# firmware_core/CMakeLists.txt): base cannot include an interpolator header, and the interpolator
# cannot include the plan stage's, while each compiles its own headers.
function(glidepath_add_core_layering_test stage forbidden_stage)
  set(includes "$<TARGET_PROPERTY:glidepath_core_${stage},INCLUDE_DIRECTORIES>")
  add_test(NAME layering.core_${stage}_cannot_include_${forbidden_stage}_headers
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh ${CMAKE_CXX_COMPILER}
            ${CMAKE_CURRENT_SOURCE_DIR}/core_${stage}_allowed.cc
            ${CMAKE_CURRENT_SOURCE_DIR}/core_${stage}_forbidden.cc
            "$<JOIN:${includes},;>"
    COMMAND_EXPAND_LISTS)
endfunction()
glidepath_add_core_layering_test(base interpolator)
glidepath_add_core_layering_test(interpolator plan)
