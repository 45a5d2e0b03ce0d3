# wbcd-sim scenario, priority benchmark (docs/results.md, "Priority benchmark"): a vertical
# end-effector stroke faster than the arm can follow while the robot drives at 1 m/s. The wall
# mission's wash in free air: the plan's strokes, +-0.1 m at 5 Hz (the wall mission's: +-0.08 m
# at 0.8 Hz), ask for up to A (2 pi f)^2 = 99 m/s^2 and 3.1 m/s at the hand from 4.0 to 7.0 s.
# Every pose of the stroke is reachable (the reach check passes); what the arm cannot give is the
# acceleration under its torque limits (60, 60, 40, 12, 12, 6 N m, config/towrisir.urdf).
# The wall the plan needs for its face stands beyond the end of the run (x from 50 m), so the hand
# strokes in the air at 0.61 m left of the path and touches nothing.
#
# How it is known to be infeasible (scripts/missions): the hand moves about +-0.044 m (0.031 m
# RMS about its mean; hierarchical) for the plan's +-0.1 m (0.071 m), lagging it; in every
# formulation the end-effector error over 4-7 s is 0.12-0.13 m RMS, and some commanded torque is
# on its limit on 2700-2750 of the 3300 stroke ticks (summary.json torque_at_limit_ticks;
# drive.yaml: 0).
duration_s: 8.0
controller_config: ../wbcd.yaml
mission: wall
realtime: false
drive: {speed_m_s: 1.0, accel_m_s2: 0.5}   # 1 m/s from t = 2 s
world:
  wheel_friction: 0.8
  wheel_rolling_friction: 0.0
  bumps: []
  end_effector: {radius_m: 0.04, friction: 0.2}
  wall:
    x_start_m: 50.0              # beyond the run (the base reaches x = 7 m): strokes in the air
    x_end_m: 51.0
    face_y_m: 0.65               # the plan's face: the hand strokes at y = 0.61 m [m]
    height_m: 1.5
    thickness_m: 0.1
    friction: 0.2
wall_mission:
  contact_start_s: 4.0           # the metrics window (ee_pos_rms_m): the strokes [s]
  contact_end_s: 7.0
  lead_s: 0.3                    # the strokes start at 3.7 s, their amplitude ramped in over one period
  approach_duration_s: 1.5
  retreat_duration_s: 1.0
  x_rel_m: 0.45                  # ahead of the planned base [m]
  height_m: 0.8                  # centre of the strokes, world z [m]
  push_depth_m: 0.0
  stroke_amplitude_m: 0.1        # [m]
  stroke_period_s: 0.2           # 5 Hz [s]
  normal_force_min_n: 2.0
  normal_force_max_n: 100.0
