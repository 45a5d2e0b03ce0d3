#The rig's engine (docs/can.md, "The rig"): the nodes with their devices, the Bullet world behind them, the
#fault script.Sources relative to sim_backend / rig /.
#The node side of every CAN device profile (node_device.h), registered in node_devices.cc.
set(RIG_ENGINE_SOURCES fault_script.cc rig_node.cc rig.cc node_devices.cc
  base_position_node.cc cia402_node.cc hydraulic_joint_node.cc imu_node.cc)
