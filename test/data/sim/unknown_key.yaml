# A drive scenario with a typo: must be refused with file:line:key.
duration_s: 0.1
controller_config: ../../../config/wbcd.yaml
drive:
  speed_m_s: 1.0
  accel_m_s2: 0.5
  acel_m_s2: 0.5
world:
  ground: flat
  wheel_friction: 0.8
  wheel_rolling_friction: 0.0
