# wbcd-sim scenario: straight drive on flat ground (schema: docs/simulation.md, "wbcd-sim").
# Override any key with --set, e.g. `wbcd-sim run config/scenarios/drive.yaml --out out/drive
# --set drive.speed_m_s=0.5`, and the controller configuration's with --set config.<key>.
duration_s: 10.0                 # simulated time [s]
controller_config: ../wbcd.yaml  # relative to this file
mission: drive                   # drive | door | wall
realtime: false                  # true: paced to the wall clock; false: lockstep, fast
drive:
  speed_m_s: 1.0                 # cruise speed along world x [m/s]
  accel_m_s2: 0.5                # ramp from standstill [m/s^2]
world:
  wheel_friction: 0.8            # Coulomb coefficient wheel-ground [-]
  wheel_rolling_friction: 0.0    # rolling resistance [m]
  bumps: []                      # flat ground
  end_effector: {radius_m: 0.04, friction: 0.3}  # sphere collider at arm_ee [m, -]
