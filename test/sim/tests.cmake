# Simulation backend tests (docs/simulation.md, "Tests"). Paths relative to test/.
wbcd_add_gtest(sim_backend_test
  SOURCES sim/sim_backend_test.cc
  LIBS wbcd::scenario wbcd::estimation wbcd::config wbcd_test_support)
wbcd_add_gtest(sim_closed_loop_test
  SOURCES sim/closed_loop_test.cc
  LIBS wbcd::scenario wbcd::config wbcd_test_support)
wbcd_add_gtest(sim_tool_test
  SOURCES sim/sim_tool_test.cc
  LIBS wbcd_test_support nlohmann_json::nlohmann_json)
add_dependencies(sim_tool_test wbcd-sim)
target_compile_definitions(sim_tool_test PRIVATE WBCD_SIM_TOOL="$<TARGET_FILE:wbcd-sim>")
# The two missions against their targets (docs/simulation.md, "wbcd-sim"; label scenario: Release
# only, scripts/test).
wbcd_add_gtest(sim_scenario_test
  SOURCES sim/scenario_test.cc
  LIBS wbcd_test_support nlohmann_json::nlohmann_json
  LABELS scenario)
add_dependencies(sim_scenario_test wbcd-sim)
target_compile_definitions(sim_scenario_test PRIVATE WBCD_SIM_TOOL="$<TARGET_FILE:wbcd-sim>")
wbcd_add_gtest(sim_world_objects_test
  SOURCES sim/world_objects_test.cc
  LIBS wbcd::scenario wbcd::estimation wbcd::config wbcd_test_support)
wbcd_add_gtest(sim_sensor_model_test
  SOURCES sim/sensor_model_test.cc
  LIBS wbcd::scenario wbcd::config wbcd_test_support)
