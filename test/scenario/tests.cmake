# The tests of scenario/ and of wbcd-sim, which runs its files (docs/simulation.md, "Tests").
# Paths relative to test/.
wbcd_add_gtest(sim_closed_loop_test
  SOURCES scenario/closed_loop_test.cc
  LIBS wbcd::scenario wbcd::config wbcd_test_support)
wbcd_add_gtest(sim_tool_test
  SOURCES scenario/sim_tool_test.cc
  LIBS wbcd_test_support wbcd::wbc_qp nlohmann_json::nlohmann_json)
add_dependencies(sim_tool_test wbcd-sim)
target_compile_definitions(sim_tool_test PRIVATE WBCD_SIM_TOOL="$<TARGET_FILE:wbcd-sim>")
# The two missions against their targets (docs/simulation.md, "wbcd-sim"; label scenario: Release
# only, scripts/test), and the robustness subset of docs/results.md, "Robustness".
wbcd_add_gtest(sim_scenario_test
  SOURCES scenario/scenario_test.cc
  LIBS wbcd_test_support nlohmann_json::nlohmann_json
  LABELS scenario)
add_dependencies(sim_scenario_test wbcd-sim)
target_compile_definitions(sim_scenario_test PRIVATE WBCD_SIM_TOOL="$<TARGET_FILE:wbcd-sim>")
# The priority benchmark's scenario files load, validate and run 20 ticks (docs/results.md,
# "Priority benchmark"); cheap, so in every build.
wbcd_add_gtest(priority_scenarios_test
  SOURCES scenario/priority_scenarios_test.cc
  LIBS wbcd::scenario wbcd_test_support nlohmann_json::nlohmann_json)
add_dependencies(priority_scenarios_test wbcd-sim)
target_compile_definitions(priority_scenarios_test PRIVATE WBCD_SIM_TOOL="$<TARGET_FILE:wbcd-sim>")
# wbcd-sim's report on synthetic ticks: the end-effector window (docs/simulation.md, "Outputs in DIR").
wbcd_add_gtest(sim_report_test
  SOURCES scenario/sim_report_test.cc
  LIBS wbcd_sim_report nlohmann_json::nlohmann_json)
# The scenario file's plant, pushes and terrain keys and `--set` on list entries and absent keys
# (docs/simulation.md, "Scenario files").
wbcd_add_gtest(scenario_loader_test
  SOURCES scenario/scenario_loader_test.cc
  LIBS wbcd::scenario)
# A push and a payload in the plant reach the closed loop (docs/simulation.md, "The plant").
wbcd_add_gtest(sim_plant_closed_loop_test
  SOURCES scenario/plant_closed_loop_test.cc
  LIBS wbcd::scenario wbcd::config wbcd_test_support)
# The tick against its reference implementation on the door mission's recorded ticks
# (docs/benchmarks.md, "The controller tick").
wbcd_add_gtest(tick_reference_test
  SOURCES scenario/tick_reference_test.cc
  LIBS wbcd::scenario wbcd::config)
