# Transport tests (hal/can). Paths relative to test/.
wbcd_add_gtest(hal_can_transport_test
  SOURCES hal/can/transport_test.cc
  LIBS wbcd::hal_can)
# SocketCAN on a real kernel: in the VM (test/vcan_vm) with WBCD_TEST_CAN_INTERFACE set to a
# vcan; on a kernel without CAN it checks the error message instead.
wbcd_add_gtest(hal_socketcan_test
  SOURCES hal/can/socketcan_test.cc
  LIBS wbcd::hal_can)
wbcd_add_gtest(hal_can_map_test
  SOURCES hal/can/can_map_test.cc
  LIBS wbcd::config)
