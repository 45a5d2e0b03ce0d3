# The rig's device emulations (CiA 402 drive, hydraulic node, IMU, base position): sources relative to sim_backend/rig/.
