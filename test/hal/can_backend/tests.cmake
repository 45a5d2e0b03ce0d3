# The CAN backend with the rig in one process, over in-memory buses (no kernel needed).
wbcd_add_gtest(hal_can_backend_rig_test
  SOURCES hal/can_backend/can_backend_rig_test.cc support/no_alloc_guard.cc
  LIBS wbcd::hal_can_backend wbcd::rig_engine wbcd::scenario wbcd::config)
wbcd_add_gtest(hal_rig_fault_script_test
  SOURCES hal/can_backend/fault_script_test.cc
  LIBS wbcd::rig_engine)
