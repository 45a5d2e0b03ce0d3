# hal_devices: the device profiles on plain values (no frames): CiA 402 drives in cyclic
# synchronous torque mode, the hydraulic joint nodes (CiA 408-inspired), the IMU and
# base-position nodes, and the joint scaling (counts, per-mille, direction, offset).
add_library(hal_devices
  base_position_node.cc
  cia402.cc
  hydraulic_joint.cc
  imu_node.cc
  joint_scaling.cc
)
add_library(wbcd::hal_devices ALIAS hal_devices)
wbcd_target_settings(hal_devices)
target_include_directories(hal_devices PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
