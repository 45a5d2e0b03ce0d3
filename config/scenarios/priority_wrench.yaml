# wbcd-sim scenario, priority benchmark (docs/results.md, "Priority benchmark"): a wrench beyond
# the wrist's torque limits while the robot drives at 1 m/s. config/scenarios/door.yaml with the
# door's spring 200 times stiffer (2000 N m/rad instead of 10): the plan still turns the hand with
# the panel through 0.75 rad, which would need 2000 x 0.75 / 0.4 = 3750 N at the contact point,
# against the arm's torque limits (60, 60, 40, 12, 12, 6 N m, config/towrisir.urdf). The panel
# hardly moves, the hand's reference runs into it, and the arm's task is infeasible under the
# torque bounds, not kinematically.
#
# How it is known to be infeasible (scripts/missions, every formulation): the door opens
# 0.046-0.060 rad of the planned 0.75; the hand's normal force on the panel is 35 N median and
# 196 N at most (hierarchical, timeseries.csv ee_fn); the end-effector error over the contact
# (7.01 to about 7.83 s) is 0.24-0.25 m RMS and 1.3-1.9 rad; and some commanded torque is on its
# limit on 460-1070 ticks (summary.json torque_at_limit_ticks; door.yaml's whole run: 5-6).
# Geometry and timing: door.yaml's (the hand meets the panel at t = 7 s).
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
    stiffness_nm_per_rad: 2000.0 # 200 x door.yaml's: the push is beyond the arm [N m/rad]
    damping_nms_per_rad: 2.0     # [N m s/rad]
    friction: 0.3                # panel-end effector Coulomb coefficient
door_mission:
  contact_time_s: 7.0            # the end effector meets the door (paper: t ~ 7 s)
  contact_radius_m: 0.4          # contact point from the hinge along the panel [m]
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
