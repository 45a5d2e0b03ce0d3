# Device profile tests (hal/devices, and the rig's device emulations in sim_backend/rig).
wbcd_add_gtest(hal_devices_cia402_test
  SOURCES hal/devices/cia402_test.cc
  LIBS wbcd::hal_devices wbcd::rig_nodes)
wbcd_add_gtest(hal_devices_hydraulic_joint_test
  SOURCES hal/devices/hydraulic_joint_test.cc
  LIBS wbcd::hal_devices wbcd::rig_nodes)
wbcd_add_gtest(hal_devices_joint_scaling_test
  SOURCES hal/devices/joint_scaling_test.cc
  LIBS wbcd::hal_devices)
wbcd_add_gtest(hal_devices_sensor_nodes_test
  SOURCES hal/devices/sensor_nodes_test.cc
  LIBS wbcd::hal_devices)
