# A drive scenario with a typo: must be refused with file:line:key.
duration_s: 0.1
controller_config: ../../../config/wbcd.yaml
mission: drive
drive:
  speed_m_s: 1.0
  acel_m_s2: 0.5
  accel_m_s2: 0.5
world:
  wheel_friction: 0.8
  wheel_rolling_friction: 0.0
  bumps: []
  end_effector: {radius_m: 0.04, friction: 0.3}
