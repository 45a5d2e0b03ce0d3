# wbcd-sim scenario: the paper's first mission (sec. 4.1, Fig. 5a, 6(1a-1c)). Flat ground, the
# robot drives straight at 1 m/s; a door beside the path (hinge on the far side, a virtual
# torsional spring at its axis) is met by the end effector at t = 7 s, pushed open while the
# robot passes, then released. Schema: docs/simulation.md.
#
# Geometry: the base starts at x = 0 and is at x = 6.0 m at t = 7 s (2 s ramp at 0.5 m/s^2,
# then 1 m/s). The contact point, 0.5 m from the hinge on the robot's face of the closed panel
# (0.05 m from its free edge: a short slide to the edge, docs/planner.md, "The door's release"),
# is then 0.55 m ahead of the base origin and 0.45 m to its left. At another drive.speed_m_s the
# phases keep their places along the path (times_at_speed_m_s below).
duration_s: 10.0
controller_config: ../wbcd.yaml
mission: door
realtime: false
drive: {speed_m_s: 1.0, accel_m_s2: 0.5}
world:
  wheel_friction: 0.8
  wheel_rolling_friction: 0.0
  bumps: []
  end_effector: {radius_m: 0.04, friction: 0.3}
  door:
    hinge_x_m: 6.61              # hinge axis in world [m]
    hinge_y_m: 0.95
    closed_yaw_rad: -1.5707963   # closed panel points from the hinge towards -y (the path)
    panel_length_m: 0.55         # hinge to free edge: the free edge is 0.40 m from the path
    panel_height_m: 1.0
    panel_bottom_z_m: 0.3
    thickness_m: 0.04
    mass_kg: 5.0
    stiffness_nm_per_rad: 10.0   # virtual spring at the axis [N m/rad]
    damping_nms_per_rad: 2.0     # [N m s/rad]
    friction: 0.3                # panel-end effector Coulomb coefficient
door_mission:
  contact_time_s: 7.0            # the end effector meets the door (paper: t ~ 7 s)
  contact_radius_m: 0.5          # contact point from the hinge along the panel [m]
  height_m: 0.8                  # world z of the end effector at the door [m]
  push_depth_m: 0.01             # reference inside the face while pushing [m]
  open_angle_rad: 0.75           # planned door angle at the end of the push [rad]
  reach_duration_s: 2.0          # arm out to the pre-contact pose [s]
  settle_duration_s: 0.6         # end effector stops in the world at the door [s]
  push_duration_s: 0.6           # door 0 -> open_angle_rad [s]
  slide_duration_s: 0.2          # along the panel to beyond its free edge [s] ...
  slide_end_angle_rad: 0.5       # ... while the door closes to this angle [rad]
  release_duration_s: 0.7        # beyond the free edge -> retract pose [s]
  retract_m: 0.1                 # retract pose: pre-contact pose this much nearer the path [m]
  retract_x_rel_m: 0.4           # ... and this far ahead of the planned base [m]
  max_push_force_n: 50.0         # the push on the panel is bounded to this over the push [N]
  times_at_speed_m_s: 1.0        # the times above are for 1 m/s; at another drive.speed_m_s
                                 # the phases keep their places along the path [m/s]
