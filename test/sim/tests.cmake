# Simulation backend tests (issue 6). Paths relative to test/.
wbcd_add_gtest(sim_backend_test
  SOURCES sim/sim_backend_test.cc
  LIBS wbcd::sim_backend wbcd::config wbcd_test_support)
wbcd_add_gtest(sim_closed_loop_test
  SOURCES sim/closed_loop_test.cc
  LIBS wbcd::sim_backend wbcd::config wbcd_test_support)
