# The CAN map of TowrISIR (docs/can.md, "The CAN map"): buses, nodes, PDO layouts and joint
# scaling. Read by wbcd (backend: can) and by wbcd-rig, which emulates every node listed here.
# q_model = direction * q_node + offset_rad; torque and velocity take the same direction.
version: 1
bus_load_ceiling: 0.7        # the daemon refuses to start above this budgeted load [0..1]
heartbeat:
  master_ms: 20              # the daemon's heartbeat; every node consumes it (0x1016)
  node_ms: 20                # written to every node's 0x1017
  timeout_ms: 100            # silence after which a node (or, at the node, the master) is lost
pdo_timeout_periods: 3       # control periods without a node's TPDOs: the node timed out
tpdo_wait_us: 0              # wait in Read for late TPDOs (synchronous window) [us]; 0: none
sdo_timeout_ms: 200          # one SDO transfer at start-up
enable_timeout_ms: 1000      # NMT start to every drive enabled (CiA 402, hydraulic FSM)

# One bus per leg (three hydraulic joints and the wheel drive), the arm on two, the sensors on
# two (a classical bus holds only about 5 PDOs at 1 kHz). The leg and arm buses run CAN FD with
# bit-rate switch and one TPDO per node: at 1 kHz a leg's 4 RPDOs and 8 classical TPDOs would
# take 140 % of a classical 1 Mbit/s bus (docs/can.md, "Bus load").
buses:
  - {name: leg_lf, interface: can0, bitrate: 1.0e6, fd: true, data_bitrate: 5.0e6}
  - {name: leg_rf, interface: can1, bitrate: 1.0e6, fd: true, data_bitrate: 5.0e6}
  - {name: leg_lh, interface: can2, bitrate: 1.0e6, fd: true, data_bitrate: 5.0e6}
  - {name: leg_rh, interface: can3, bitrate: 1.0e6, fd: true, data_bitrate: 5.0e6}
  - {name: arm_a, interface: can4, bitrate: 1.0e6, fd: true, data_bitrate: 5.0e6}
  - {name: arm_b, interface: can5, bitrate: 1.0e6, fd: true, data_bitrate: 5.0e6}
  - {name: imu_bus, interface: can6, bitrate: 1.0e6}
  - {name: gps_bus, interface: can7, bitrate: 1.0e6}

# PDO layouts per profile: "INDEX:SUB TYPE" (docs/can-devices.md lists the objects). The
# daemon writes them to every node by SDO at start-up (CiA 301 remapping sequence).
profiles:
  cia402_drive:
    rpdo1: ["0x6040:0 u16", "0x6071:0 i16"]                    # controlword, target torque
    # statusword, position, torque, velocity: one 12-byte CAN FD PDO (CiA 1301 allows 64)
    tpdo1: ["0x6041:0 u16", "0x6064:0 i32", "0x6077:0 i16", "0x606C:0 i32"]
  hydraulic_joint:
    rpdo1: ["0x2100:0 u16", "0x2110:0 i16"]                    # control word, torque setpoint
    # status, position, load cell, velocity, chamber pressures A and B: 16 bytes
    tpdo1: ["0x2101:0 u16", "0x2120:0 i32", "0x2122:0 i16", "0x2121:0 i32", "0x2130:0 u16",
            "0x2131:0 u16"]
  # The sensor nodes send classical 8-byte PDOs (their bus is classical CAN).
  imu:
    tpdo1: ["0x2200:1 i16", "0x2200:2 i16", "0x2200:3 i16", "0x2200:4 i16"]  # quaternion w x y z
    tpdo2: ["0x2201:1 i16", "0x2201:2 i16", "0x2201:3 i16", "0x2202:0 u16"]  # w_WB in B, status
  base_position:
    tpdo1: ["0x2300:1 i32", "0x2300:2 i32"]                    # p_WBo x, y
    tpdo2: ["0x2300:3 i32", "0x2302:0 u16"]                    # p_WBo z, status
    tpdo3: ["0x2301:1 i16", "0x2301:2 i16", "0x2301:3 i16"]    # v_WBo x y z

# Hydraulic joints: 17-bit absolute encoders on the joint (131072 / 2 pi counts per rad),
# 0.01 N m per torque LSB. Wheels: 4096-count encoders behind a 10:1 gear, rated 20 N m. The
# right side's wheel motors are mirrored (direction -1); the knees' encoders read zero 0.5 rad
# from the model's zero (offset).
devices:
  - {name: lf_haa, profile: hydraulic_joint, bus: leg_lf, node: 1, counts_per_rad: 20860.7567, direction: 1, torque_lsb_nm: 0.01}
  - {name: lf_hfe, profile: hydraulic_joint, bus: leg_lf, node: 2, counts_per_rad: 20860.7567, direction: 1, torque_lsb_nm: 0.01}
  - {name: lf_kfe, profile: hydraulic_joint, bus: leg_lf, node: 3, counts_per_rad: 20860.7567, direction: 1, offset_rad: -0.5, torque_lsb_nm: 0.01}
  - {name: lf_wheel, profile: cia402_drive, bus: leg_lf, node: 4, counts_per_rad: 6518.9865, direction: 1, rated_torque_nm: 20.0}
  - {name: rf_haa, profile: hydraulic_joint, bus: leg_rf, node: 1, counts_per_rad: 20860.7567, direction: 1, torque_lsb_nm: 0.01}
  - {name: rf_hfe, profile: hydraulic_joint, bus: leg_rf, node: 2, counts_per_rad: 20860.7567, direction: 1, torque_lsb_nm: 0.01}
  - {name: rf_kfe, profile: hydraulic_joint, bus: leg_rf, node: 3, counts_per_rad: 20860.7567, direction: 1, offset_rad: -0.5, torque_lsb_nm: 0.01}
  - {name: rf_wheel, profile: cia402_drive, bus: leg_rf, node: 4, counts_per_rad: 6518.9865, direction: -1, rated_torque_nm: 20.0}
  - {name: lh_haa, profile: hydraulic_joint, bus: leg_lh, node: 1, counts_per_rad: 20860.7567, direction: 1, torque_lsb_nm: 0.01}
  - {name: lh_hfe, profile: hydraulic_joint, bus: leg_lh, node: 2, counts_per_rad: 20860.7567, direction: 1, torque_lsb_nm: 0.01}
  - {name: lh_kfe, profile: hydraulic_joint, bus: leg_lh, node: 3, counts_per_rad: 20860.7567, direction: 1, offset_rad: -0.5, torque_lsb_nm: 0.01}
  - {name: lh_wheel, profile: cia402_drive, bus: leg_lh, node: 4, counts_per_rad: 6518.9865, direction: 1, rated_torque_nm: 20.0}
  - {name: rh_haa, profile: hydraulic_joint, bus: leg_rh, node: 1, counts_per_rad: 20860.7567, direction: 1, torque_lsb_nm: 0.01}
  - {name: rh_hfe, profile: hydraulic_joint, bus: leg_rh, node: 2, counts_per_rad: 20860.7567, direction: 1, torque_lsb_nm: 0.01}
  - {name: rh_kfe, profile: hydraulic_joint, bus: leg_rh, node: 3, counts_per_rad: 20860.7567, direction: 1, offset_rad: -0.5, torque_lsb_nm: 0.01}
  - {name: rh_wheel, profile: cia402_drive, bus: leg_rh, node: 4, counts_per_rad: 6518.9865, direction: -1, rated_torque_nm: 20.0}
  - {name: arm_1, profile: cia402_drive, bus: arm_a, node: 1, counts_per_rad: 1043037.835, direction: 1, rated_torque_nm: 30.0}
  - {name: arm_2, profile: cia402_drive, bus: arm_a, node: 2, counts_per_rad: 1043037.835, direction: 1, rated_torque_nm: 30.0}
  - {name: arm_3, profile: cia402_drive, bus: arm_a, node: 3, counts_per_rad: 1043037.835, direction: 1, rated_torque_nm: 20.0}
  - {name: arm_4, profile: cia402_drive, bus: arm_b, node: 1, counts_per_rad: 1043037.835, direction: 1, rated_torque_nm: 6.0}
  - {name: arm_5, profile: cia402_drive, bus: arm_b, node: 2, counts_per_rad: 1043037.835, direction: 1, rated_torque_nm: 6.0}
  - {name: arm_6, profile: cia402_drive, bus: arm_b, node: 3, counts_per_rad: 1043037.835, direction: 1, rated_torque_nm: 3.0}
  - {name: imu, profile: imu, bus: imu_bus, node: 100}
  - {name: base_position, profile: base_position, bus: gps_bus, node: 101}
