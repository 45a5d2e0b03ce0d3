# The rig's device emulations (CiA 402 drive, hydraulic node, IMU, base position): sources relative to sim_backend/rig/.
list(APPEND RIG_NODES_SOURCES
  cia402_device.cc
  hydraulic_joint_device.cc
)
