# The drive with real-looking sensors and actuators (sim_tool_test): encoder noise and IMU
# noise, a GPS with 5 ms latency, first-order actuators. Must still drive without falling.
duration_s: 2.0
controller_config: ../../../config/wbcd.yaml
mission: drive
drive: {speed_m_s: 0.5, accel_m_s2: 0.5}
world:
  wheel_friction: 0.8
  wheel_rolling_friction: 0.0
  bumps: []
  end_effector: {radius_m: 0.04, friction: 0.3}
sensors:
  joint_position: {noise_std: 1.0e-4}           # [rad]
  joint_velocity: {noise_std: 1.0e-3}           # [rad/s]
  imu_orientation: {noise_std: 1.0e-4}          # [rad]
  imu_angular_velocity: {noise_std: 1.0e-3, bias: 1.0e-4}  # [rad/s]
  gps_position: {noise_std: 1.0e-4, latency_periods: 5}  # [m]
  gps_velocity: {noise_std: 1.0e-3, latency_periods: 5}  # [m/s]
  seed: 3
actuators:
  leg_bandwidth_hz: 100.0       # hydraulic servo valves
  wheel_bandwidth_hz: 200.0     # electric drives
  arm_bandwidth_hz: 200.0
