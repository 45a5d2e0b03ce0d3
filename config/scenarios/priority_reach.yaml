# wbcd-sim scenario, priority benchmark (docs/results.md, "Priority benchmark"): a reach beyond
# the arm's workspace while the robot drives at 1 m/s. The wall mission's hand target is put on a
# wall 1.4 m to the left of the path (the wall mission's own wall, at 0.65 m, is reached with the
# arm half out): from 2.2 s the target is blended to 0.45 m ahead of the base, 1.36 m to its left
# and 0.8 m high, held there (no strokes) from 3.7 to 7.0 s, then brought back. The arm's task is
# infeasible kinematically: no torque gives the hand that position, so every formulation must
# leave its error, and the question is what the rest of the stack (CoM, wheels) pays for it.
#
# How it is known to be infeasible: the arm IK (docs/planner.md, "Reach check") cannot reach the
# target, and wbcd-sim refuses this file with `--set reach_check=true` (asserted by
# priority_scenarios_test), hence reach_check: false here. Measured (scripts/missions, every
# formulation that stays up): the stretched hand stops at y = 0.86 m, the end-effector error is
# 0.50-0.51 m RMS over 4-7 s, and the hand never touches the wall.
duration_s: 8.0
controller_config: ../wbcd.yaml
mission: wall
realtime: false
reach_check: false               # the plan is unreachable on purpose (above)
drive: {speed_m_s: 1.0, accel_m_s2: 0.5}   # 1 m/s from t = 2 s
world:
  wheel_friction: 0.8
  wheel_rolling_friction: 0.0
  bumps: []
  end_effector: {radius_m: 0.04, friction: 0.2}
  wall:
    x_start_m: 1.0
    x_end_m: 12.0
    face_y_m: 1.4                # the face towards the path, on the left, out of reach [m]
    height_m: 1.5
    thickness_m: 0.1
    friction: 0.2
wall_mission:
  contact_start_s: 4.0           # the metrics window (ee_pos_rms_m): the hold [s]
  contact_end_s: 7.0
  lead_s: 0.3
  approach_duration_s: 1.5       # blend to the unreachable target from 2.2 s [s]
  retreat_duration_s: 1.0
  x_rel_m: 0.45                  # target ahead of the planned base, as the wall mission's [m]
  height_m: 0.8                  # world z [m]
  push_depth_m: 0.0
  stroke_amplitude_m: 0.0        # no strokes: the reach alone
  stroke_period_s: 1.25
  normal_force_min_n: 2.0
  normal_force_max_n: 100.0
