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
