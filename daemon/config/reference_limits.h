#pragma once
// safety.reference_limits of config/wbcd.yaml (docs/configuration.md): plain data, apart from
// config.h so that the reference validator and its tests need nothing else of the configuration.

namespace wbcd {

/// Bounds and rate limits of an incoming reference_t (safety.reference_limits): a reference
/// outside them is rejected and counted, never used (docs/daemon.md, "Reference validation").
struct ReferenceLimits {
  double com_z_min_m = 0.2;                 ///< lowest CoM height p_WG.z [m]
  double com_z_max_m = 1.0;                 ///< highest CoM height p_WG.z [m]
  double max_abs_xy_m = 1000.0;             ///< |p_WG.x|, |p_WG.y|, |p_WE.x|, |p_WE.y| [m]
  double max_speed_m_s = 3.0;               ///< |v_WG|, |v_WE| [m/s]
  double max_accel_m_s2 = 30.0;             ///< |a_WG|, |a_WE| [m/s^2]
  double max_angular_rate_rad_s = 5.0;      ///< |w_G|, |w_WB_W|, |w_WE| [rad/s]
  double max_angular_accel_rad_s2 = 100.0;  ///< |dw_WE| [rad/s^2]
  double max_wheel_rate_rad_s = 40.0;       ///< |qd_wheel| [rad/s]
  double max_wheel_accel_rad_s2 = 400.0;    ///< |qdd_wheel| [rad/s^2]
  double max_ee_distance_m = 2.0;           ///< |p_WE - p_WG|: the arm's reach and then some [m]
  double max_suspension_x_m = 1.0;          ///< |suspension_x_B| [m]
  double max_validity_s = 10.0;             ///< validity_us above this is out of range [s]
  /// Jump limits between consecutive accepted references: |delta p| <= rate * dt +
  /// jump_tolerance_m, dt the time between their receipts (at least 1 ms, at most the stream
  /// timeout).
  double max_com_rate_m_s = 3.0;   ///< CoM position p_WG [m/s]
  double max_ee_rate_m_s = 3.0;    ///< end-effector position p_WE [m/s]
  double jump_tolerance_m = 0.01;  ///< [m]
  /// A stream that starts (first reference, or first after a gap) must have its CoM and hand
  /// within this of the measured ones [m].
  double resume_tolerance_m = 0.05;
  /// The largest hand_force_n [N]: not a key of its own, the loader sets it to
  /// controller.hand_force.max_force_n, the controller's own bound (one value for both).
  double max_hand_force_n = 50.0;
};

}  // namespace wbcd
