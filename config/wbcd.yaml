# wbcd configuration (schema: docs/configuration.md). Units: SI, angles in rad.
version: 1
control_period_s: 0.001          # 1 kHz control loop
backend: sim                     # sim (Bullet, sim_backend/) | can (SocketCAN, hal/)
can_map: can/towrisir.yaml       # the CAN map (docs/can.md), relative to this file; used by backend: can

robot:
  urdf: towrisir.urdf            # relative to this file
  # Actuated joints in velocity order; must be the URDF's movable joints in declaration order.
  joints: [lf_haa, lf_hfe, lf_kfe, rf_haa, rf_hfe, rf_kfe,
           lh_haa, lh_hfe, lh_kfe, rh_haa, rh_hfe, rh_kfe,
           lf_wheel, rf_wheel, lh_wheel, rh_wheel,
           arm_1, arm_2, arm_3, arm_4, arm_5, arm_6]
  arm_root_joint: arm_1          # its subtree is the arm; the rest is the quadruped (eq. 4)
  end_effector_frame: arm_ee
  wheel_radius_m: 0.1
  # Nominal standing posture: wheels straight below the HFE joints, quadruped CoM at 0.4735 m
  # (docs/robot-model.md derives it). Arm folded over the trunk.
  nominal_posture: [0.0, 0.9, -1.7362, 0.0, 0.9, -1.7362,
                    0.0, 0.9, -1.7362, 0.0, 0.9, -1.7362,
                    0.0, 0.0, 0.0, 0.0,
                    0.0, -0.5, 1.2, 0.0, -0.7, 0.0]

controller:
  formulation: nullspace_opspace  # nullspace_opspace | nullspace_jointspace | weighted | hierarchical
  nullspace_metric: contact_consistent  # contact_consistent (Nc inv(M)) | inverse_inertia (paper)
  eigen_truncation: trace         # eq. (20)'s rule: trace (eigen_threshold x trace(J G J')) | task_inertia
  eigen_threshold: 1.0e-6         # eq. (20) truncation of small eigenvalues (rule trace)
  task_inertia_threshold: 0.05    # eq. (20), rule task_inertia: share of a direction's own freedom kept
  regularization: 1.0e-6          # eps in H = A W A' + eps I
  friction_mu: 0.6
  normal_force_min_n: 20.0
  normal_force_max_n: 1500.0
  # Margins (docs/controller.md, "Margins"): the pyramid at friction_mu * (1 - friction_margin);
  # slip detection per wheel and its reaction; the known latency of the measurements [s].
  friction_margin: 0.1
  slip: {on_speed_m_s: 0.05, off_speed_m_s: 0.02, confirm_ticks: 5, release_ticks: 50,
         friction_scale: 0.5}
  measurement_latency_s: 0.0
  qp_max_iterations: 200
  qp_time_budget_s: 4.0e-4
  tasks:                          # priority 0 is the highest
    # com rows: [base orientation, a PD (`momentum`: the paper's eq. 26, kd on the quadruped's
    # average angular velocity, kp 0); CoM position] (docs/controller.md, "The CoM task's angular
    # rows"). Weights 1e4, 1e2, 1, 1e-2: a factor 100 per priority level, the priority in the
    # cost too, where the constraints make the tasks conflict (docs/controller.md, "Priority in
    # the weights": with these the default formulation is within 2 % of the strict hierarchy).
    - {name: com, type: com, priority: 0, weight: 1.0e4, angular: base_orientation,
       kp: [100, 100, 100, 400, 400, 400], kd: [20, 20, 20, 40, 40, 40]}
    - {name: wheels, type: wheels, priority: 1, weight: 100.0, kp: 625.0, kd: 50.0}
    - {name: end_effector, type: end_effector, priority: 2, weight: 1.0,
       kp: [200, 200, 200, 400, 400, 400], kd: [28, 28, 28, 40, 40, 40]}
    - {name: posture, type: posture, priority: 3, weight: 0.01, kp: 100.0, kd: 20.0}
  # The end-effector task's force row, when the planner asks for one (docs/controller.md,
  # "Force-regulated hand contact"): a_n = force_gain (f_d - f_m) + force_integral_gain
  # int (f_d - f_m) dt - normal_damping v_n.
  hand_force:
    force_gain: 0.1               # [m/s^2 per N]
    force_integral_gain: 1.0      # [m/s^3 per N]
    normal_damping: 20.0          # [1/s]
    filter_time_s: 0.005          # low-pass of the measured force [s]
    max_force_n: 50.0             # largest command and fed-forward force [N]
    max_normal_accel_m_s2: 5.0    # bound of |a_n| [m/s^2]
    contact_offset_m: 0.04        # contact point from the end-effector frame along the axis [m]
  # The hand's unknown load (a payload), estimated from the end-effector task's pose error and
  # told to the dynamics as a known wrench (docs/controller.md, "The hand's unknown load").
  hand_load:
    force_gain: 200.0             # [N/(m s)]
    moment_gain: 0.5              # [N m/(rad s)]
    max_force_n: 40.0             # the arm's rated payload, 4 kg [N]
    max_moment_nm: 4.0            # 40 N at 0.1 m [N m]
    learn_max_error_m: 0.05       # beyond: a reference not reached yet, not a load [m]
    learn_max_rotation_rad: 0.5   # [rad]
    learn_min_limit_distance_rad: 0.1  # nor near an arm joint's limit: the limit's error [rad]

safety:
  qp_failure_ticks: 10            # consecutive QP failures before FAULT
  reference_timeout_s: 0.1        # no valid reference for longer: hold the CoM, brake
  overrun_streak: 5
  damping_duration_s: 1.0
  joint_damping_nms: 20.0
  sensor_timeout_s: 0.005
  command_dwell_s: 0.5            # ENABLE, CLEAR_FAULT, RELEASE_ESTOP refused this long after a mode change [s]
  command_max_age_s: 1.0          # a command (E-stop aside) with utime further from its receipt is stale [s]
  # A reference_t outside these is rejected and counted (docs/daemon.md, reference validation).
  reference_limits:
    com_z_min_m: 0.2              # CoM height band [m]
    com_z_max_m: 1.0
    max_abs_xy_m: 1000.0          # |x|, |y| of the CoM and end-effector references [m]
    max_speed_m_s: 3.0            # CoM and end-effector speeds [m/s]
    max_accel_m_s2: 30.0          # [m/s^2]
    max_angular_rate_rad_s: 5.0   # [rad/s]
    max_angular_accel_rad_s2: 100.0
    max_wheel_rate_rad_s: 40.0    # 4 m/s at r = 0.1 m [rad/s]
    max_wheel_accel_rad_s2: 400.0
    max_ee_distance_m: 2.0        # |p_WE - p_WG| [m]
    max_suspension_x_m: 1.0       # [m]
    max_validity_s: 10.0          # largest validity horizon accepted [s]
    # Jumps between consecutive references: |dp| <= rate * dt + tolerance (dt from utime).
    max_com_rate_m_s: 3.0
    max_ee_rate_m_s: 3.0
    jump_tolerance_m: 0.01
    resume_tolerance_m: 0.05      # a stream (re)starts only within this of the measured CoM and hand [m]
  # When the estimated state is unusable (invalid_state) or a joint beyond its limits
  # (joint_limit; docs/daemon.md, faults).
  estimator:
    max_speed: 100.0              # largest |v| entry [rad/s, m/s]
    joint_limit_margin: 0.1       # allowed beyond a position limit [rad]
    velocity_limit_factor: 1.5    # allowed |qd| as a multiple of the URDF limit
  # The RT thread's limits on the reference in use, relative to the measured robot
  # (docs/daemon.md, reference governor). A reference inside them passes unchanged.
  governor:
    com_max_error_xy_m: 0.05      # CoM reference from the measured CoM, horizontal [m]
    com_max_error_z_m: 0.03       # and vertical [m]
    com_max_support_offset_x_m: 0.05  # CoM from the wheels' centre, along the heading, from ENABLE's [m]
    com_max_support_offset_y_m: 0.03  # and across it [m]
    com_height_min_m: 0.40        # CoM height above the wheels' mean contact height [m]
    com_height_max_m: 0.52
    max_speed_m_s: 2.0            # CoM speed; wheel rates / r [m/s]
    max_accel_m_s2: 2.0           # CoM acceleration and speed slew; wheels / r [m/s^2]
    max_lateral_speed_m_s: 0.1    # CoM velocity across the heading (the wheels roll along it) [m/s]
    max_vertical_speed_m_s: 0.1   # [m/s]
    max_tilt_rate_rad_s: 0.2      # roll and pitch rates of the quadruped [rad/s]
    max_yaw_rate_rad_s: 0.1       # yaw rate of the quadruped: the wheels do not steer [rad/s]
    max_wheel_disagreement_m_s: 0.3  # wheel rate x r from the CoM's forward velocity reference [m/s]
    max_wheel_drift_m_s: 0.02     # the wheels' mean from it, the two sides' turn, a side's front from its hind wheel [m/s]
    max_tilt_rad: 0.1             # base roll/pitch reference from level [rad]
    max_yaw_error_rad: 0.3        # base heading reference from the measured heading [rad]
    max_angular_rate_rad_s: 1.0   # base and quadruped angular rates [rad/s]
    max_wheel_angle_error_rad: 0.5  # a held wheel's angle from its measured angle [rad]
    ee_max_error_m: 0.15          # hand reference from the measured hand [m]
    ee_max_reach_m: 0.80          # hand reference from the arm root joint [m]
    ee_max_rotation_error_rad: 0.8
    ee_max_rotation_rate_rad_s: 6.0  # the governed hand orientation turns at most this fast [rad/s]
    ee_max_speed_m_s: 1.5
    ee_max_accel_m_s2: 5.0
    ee_max_angular_rate_rad_s: 2.0
    ee_max_angular_accel_rad_s2: 20.0
    # The tasks' demands |a_ff + kd (v_ref - v) + kp (p_ref - p)|: beyond them the reference's
    # deviation from the measured state is scaled down.
    com_max_demand_m_s2: 4.0
    com_max_angular_demand_rad_s2: 5.0
    wheel_max_demand_rad_s2: 100.0
    ee_max_demand_m_s2: 30.0
    ee_max_angular_demand_rad_s2: 150.0
    # The velocity references within these of the measured ones (braking never limited).
    com_max_velocity_error_m_s: 0.1
    com_max_angular_rate_error_rad_s: 0.25
    wheel_max_rate_error_rad_s: 3.0   # from the rate that rolls at the hub's velocity
    posture_limit_margin_rad: 0.1   # arm posture kept inside the joint limits [rad]
    max_suspension_offset_m: 0.05   # suspension_x_B from its value at ENABLE [m]
    max_suspension_rate_m_s: 0.2
    # The hand's force row (docs/daemon.md, "Reference governor"): a regulated push grows at
    # most this fast (it may fall at once) [N/s], and its axis turns at most this fast [rad/s].
    hand_force_max_rate_n_s: 100.0
    hand_force_axis_max_rate_rad_s: 4.0

lcm:
  # Inputs (commands, references) and outputs (state, status) on two ports: a flood on one never
  # fills a receiver of the other (docs/daemon.md, "LCM URLs").
  url: "udpm://239.255.76.67:7667?ttl=0"
  state_url: "udpm://239.255.76.67:7668?ttl=0"
  channels:
    state: WBCD_STATE
    reference: WBCD_REFERENCE
    command: WBCD_COMMAND
    status: WBCD_STATUS
    hal_status: WBCD_HAL_STATUS
  status_rate_hz: 100.0

realtime:
  enabled: true
  priority: 80
  cpu: 1
