# scenario/: what runs a mission against the simulated robot (docs/architecture.md, "Layers"),
# above the planner and the simulator, which it joins: the scenario files (world and mission),
# the closed loop of wbcd-sim and the standing start of the daemon's and the rig's SimBackend.
add_library(wbcd_scenario STATIC scenario.cc closed_loop.cc scenario_loop.cc standing_robot.cc)
add_library(wbcd::scenario ALIAS wbcd_scenario)
wbcd_target_settings(wbcd_scenario)
target_include_directories(wbcd_scenario PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(wbcd_scenario PUBLIC wbcd::sim_backend wbcd::planner wbcd::wbc_controller
  PRIVATE wbcd::estimation wbcd::common yaml-cpp)
