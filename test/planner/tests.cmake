# Planner tests (missions and arm IK; docs/planner.md). Paths relative to test/.
wbcd_add_gtest(planner_arm_ik_test
  SOURCES planner/arm_ik_test.cc
  LIBS wbcd::planner wbcd::config wbcd_test_support)
wbcd_add_gtest(planner_arm_ik_ipopt_test
  SOURCES planner/arm_ik_ipopt_test.cc
  LIBS wbcd::planner wbcd::config wbcd_test_support PkgConfig::IPOPT)
wbcd_add_gtest(planner_mission_test
  SOURCES planner/mission_test.cc
  LIBS wbcd::planner wbcd::config wbcd_test_support)
# Phases placed along the path at any drive speed, and the door's release around its free edge
# (docs/planner.md).
wbcd_add_gtest(planner_path_timing_test
  SOURCES planner/path_timing_test.cc
  LIBS wbcd::planner wbcd::config)
wbcd_add_gtest(planner_door_release_test
  SOURCES planner/door_release_test.cc
  LIBS wbcd::planner wbcd::config)
