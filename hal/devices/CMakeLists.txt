# hal_devices: the device profiles on plain values (no frames): CiA 402 drives in cyclic
# synchronous torque mode, the hydraulic joint nodes (CiA 408-inspired), the IMU and
# base-position nodes, and the joint scaling (counts, per-mille, direction, offset).
