# wbcd-sim scenario: the paper's second mission (sec. 4.1, Fig. 5b, 6(2a-2c)). The robot drives
# at 1 m/s over two bumps, met by the front wheels at t ~ 9.8 s and 14.4 s, while the end
# effector presses on a wall beside the path and washes it with vertical strokes from 9.6 s to
# 14.6 s. CoM height reference: 0.4735 m (the nominal posture). Schema: docs/simulation.md.
#
# Geometry: the base is at x = t - 1 m for t >= 2 s; the front wheel centres are 0.37 m ahead of
# it, so the bumps' leading edges (x_center - length / 2) are at x(9.8) + 0.37 and x(14.4) + 0.37.
duration_s: 16.0
controller_config: ../wbcd.yaml
mission: wall
realtime: false
drive: {speed_m_s: 1.0, accel_m_s2: 0.5}
world:
  wheel_friction: 0.8
  wheel_rolling_friction: 0.0
  bumps:
    - {x_center_m: 9.37, height_m: 0.04, length_m: 0.4}
    - {x_center_m: 13.97, height_m: 0.04, length_m: 0.4}
  end_effector: {radius_m: 0.04, friction: 0.2}
  wall:
    x_start_m: 7.5
    x_end_m: 17.0
    face_y_m: 0.65               # the face towards the path, on the left [m]
    height_m: 1.5
    thickness_m: 0.1
    friction: 0.2                # wall-end effector Coulomb coefficient
wall_mission:
  contact_start_s: 9.6           # contact must hold from here (paper: 9.6 s) ...
  contact_end_s: 14.6            # ... to here (paper: 14.6 s) [s]
  lead_s: 0.3                    # the wash phase starts this much earlier [s]
  approach_duration_s: 1.5       # [s]
  retreat_duration_s: 1.0        # [s]
  x_rel_m: 0.45                  # end effector ahead of the planned base [m]
  height_m: 0.8                  # centre of the strokes, world z [m]
  push_depth_m: 0.01             # reference beyond the face [m]
  stroke_amplitude_m: 0.08       # [m]
  stroke_period_s: 1.25          # [s]
  normal_force_n: 5.0            # the push into the wall over the wash, regulated [N]
  force_ramp_s: 0.3              # ... ramped in over this from the wash's start [s]
  times_at_speed_m_s: 1.0        # the times above are for 1 m/s; at another drive.speed_m_s
                                 # the phases keep their places along the path [m/s]
  normal_force_min_n: 2.0        # contact counts with the normal force in this band [N]
  normal_force_max_n: 100.0
