# wbcd-sim scenario: straight drive on flat ground (issue 6). Every key is required; override
# any of them with --set, e.g. `wbcd-sim run config/scenarios/drive.yaml --out out/drive
# --set drive.speed_m_s=0.5`.
duration_s: 10.0                 # simulated time [s]
controller_config: ../wbcd.yaml  # relative to this file
drive:
  speed_m_s: 1.0                 # cruise speed along world x [m/s]
  accel_m_s2: 0.5                # ramp from standstill [m/s^2]
world:
  ground: flat                   # only flat for now
  wheel_friction: 0.8            # Coulomb coefficient wheel-ground [-]
  wheel_rolling_friction: 0.0    # rolling resistance [m]
