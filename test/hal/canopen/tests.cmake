# CANopen master tests (hal/canopen, and the rig's CANopen slave in sim_backend/rig).
wbcd_add_gtest(hal_canopen_frames_test
  SOURCES hal/canopen/frames_test.cc
  LIBS wbcd::hal_canopen)
wbcd_add_gtest(hal_canopen_sdo_test
  SOURCES hal/canopen/sdo_test.cc
  LIBS wbcd::hal_canopen wbcd::rig_nodes)
wbcd_add_gtest(hal_canopen_pdo_test
  SOURCES hal/canopen/pdo_test.cc
  LIBS wbcd::hal_canopen wbcd::rig_nodes)
wbcd_add_gtest(hal_canopen_nmt_slave_test
  SOURCES hal/canopen/nmt_slave_test.cc
  LIBS wbcd::hal_canopen wbcd::rig_nodes)
wbcd_add_gtest(hal_canopen_heartbeat_test
  SOURCES hal/canopen/heartbeat_test.cc
  LIBS wbcd::hal_canopen wbcd::rig_nodes)
# The allocation counter is compiled in (not wbcd_test_support, which pulls in all of wbc).
wbcd_add_gtest(hal_canopen_tick_no_alloc_test
  SOURCES hal/canopen/tick_no_alloc_test.cc support/no_alloc_guard.cc
  LIBS wbcd::hal_canopen Eigen3::Eigen)
