# The CAN stack's tests (docs/can.md). Each layer registers its own in a fragment.
include(${CMAKE_CURRENT_LIST_DIR}/can/tests.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/canopen/tests.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/devices/tests.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/can_backend/tests.cmake)

# Every hal_* test, for the ASan + UBSan pass of scripts/test-sanitizers (`ctest -R ^hal_`):
# the frame decoders, the SDO client, the PDO images and the backend's tables are where an
# out-of-bounds read would hide. Not under TSan: the CAN stack runs in one thread.
add_custom_target(wbcd_hal_tests DEPENDS
  hal_can_transport_test hal_socketcan_test hal_can_map_test
  hal_canopen_frames_test hal_canopen_sdo_test hal_canopen_pdo_test hal_canopen_nmt_slave_test
  hal_canopen_heartbeat_test hal_canopen_tick_no_alloc_test
  hal_devices_cia402_test hal_devices_hydraulic_joint_test hal_devices_joint_scaling_test
  hal_devices_sensor_nodes_test
  hal_can_backend_rig_test hal_rig_fault_script_test)
