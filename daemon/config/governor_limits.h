#pragma once
// safety.governor of config/wbcd.yaml (docs/configuration.md; docs/daemon.md "Reference
// governor" says what each limit protects against and how the defaults were chosen): plain
// data, apart from config.h so that the governor and its tests need nothing else.

namespace wbcd {

/// Limits the RT thread applies to the reference in use, relative to the measured robot, every
/// ACTIVE tick. A reference inside them passes unchanged.
struct GovernorLimits {
  // CoM (eq. 26), world frame W.
  double com_max_error_xy_m = 0.05;  ///< |p_WG - measured CoM| horizontally [m]
  double com_max_error_z_m = 0.03;   ///< |p_WG.z - measured CoM z| [m]
  /// The CoM reference over its wheels: its horizontal offset from the wheel hubs' centre, in
  /// the heading frame (along, across), within these of the offset at ENABLE [m]. A CoM pulled
  /// away from its wheels moves the base over them: the legs sweep to their limits.
  double com_max_support_offset_x_m = 0.05;
  double com_max_support_offset_y_m = 0.03;
  /// CoM height reference above the wheels' mean contact height: lowest, highest [m]
  /// (nominal standing 0.4735; relative to the ground under the wheels, so bumps and slopes
  /// keep the band).
  double com_height_min_m = 0.40;
  double com_height_max_m = 0.52;
  double max_speed_m_s = 2.0;  ///< |v_WG| [m/s]; wheels: |qd_wheel| * r
  /// The wheels roll along the heading: the CoM velocity reference across it (heading frame y)
  /// and vertically, and the base's roll and pitch rates, stay near zero [m/s, m/s, rad/s].
  double max_lateral_speed_m_s = 0.1;
  double max_vertical_speed_m_s = 0.1;
  double max_tilt_rate_rad_s = 0.2;
  /// The quadruped's yaw rate reference (w_G z) [rad/s]: the wheels do not steer and the
  /// controller's rolling contacts do not slip, so the robot turns only as far as its legs
  /// sweep sideways (docs/daemon.md, "Reference governor").
  double max_yaw_rate_rad_s = 0.1;
  /// Each driven wheel's rate times r within this of the CoM's forward velocity reference [m/s].
  double max_wheel_disagreement_m_s = 0.3;
  /// The wheels' mean rate times r from the CoM's forward velocity reference as asked, half the
  /// difference of the two sides (a turn), and half the difference of the front and hind wheel
  /// of one side [m/s]: beyond it the CoM moves over
  /// its wheels and the legs sweep; wheels that disagreed are then kept within it of the CoM's
  /// velocity as governed (docs/daemon.md, "Reference governor").
  double max_wheel_drift_m_s = 0.02;
  double max_accel_m_s2 = 2.0;  ///< |a_WG| and the slew of v_WG [m/s^2]; wheels / r
  // Base orientation (eq. 30).
  double max_tilt_rad = 0.1;               ///< roll/pitch of R_WB from level [rad]
  double max_yaw_error_rad = 0.3;          ///< heading of R_WB from the measured heading [rad]
  double max_angular_rate_rad_s = 1.0;     ///< |w_WB_W|, |w_G| [rad/s]
  double max_wheel_angle_error_rad = 0.5;  ///< a held wheel's angle from its measured angle [rad]
  // End effector (eq. 29), W.
  double ee_max_error_m = 0.15;  ///< |p_WE - measured hand position| [m]
  double ee_max_reach_m = 0.80;  ///< |p_WE - arm root joint origin| [m]
  /// angle of R_WE from the measured hand orientation [rad]
  double ee_max_rotation_error_rad = 0.8;
  /// how fast the governed hand orientation turns from the last governed one [rad/s]
  double ee_max_rotation_rate_rad_s = 6.0;
  double ee_max_speed_m_s = 1.5;              ///< |v_WE| [m/s]
  double ee_max_accel_m_s2 = 5.0;             ///< |a_WE| and the slew of v_WE [m/s^2]
  double ee_max_angular_rate_rad_s = 2.0;     ///< |w_WE| [rad/s]
  double ee_max_angular_accel_rad_s2 = 20.0;  ///< |dw_WE| [rad/s^2]
  // The tasks' demands, the task-space acceleration the controller is asked for (eqs. 26, 27,
  // 29): the stiffness and feed-forward part |a_ff + kp (p_ref - p)| per task; beyond it the
  // reference's deviation from the measured state is scaled down (its direction kept).
  double com_max_demand_m_s2 = 4.0;             ///< CoM, linear rows [m/s^2]
  double com_max_angular_demand_rad_s2 = 5.0;   ///< CoM task's angular rows [rad/s^2]
  double wheel_max_demand_rad_s2 = 100.0;       ///< per wheel [rad/s^2]
  double ee_max_demand_m_s2 = 30.0;             ///< hand, linear rows [m/s^2]
  double ee_max_angular_demand_rad_s2 = 150.0;  ///< hand, angular rows [rad/s^2]
  /// The damping part kd (v_ref - v): the velocity references of the CoM (linear, and the
  /// quadruped's angular rate) and of each wheel (from the rate that rolls at its hub's measured
  /// velocity) within these of the measured ones; braking (towards rest) is never limited
  /// [m/s, rad/s, rad/s].
  double com_max_velocity_error_m_s = 0.1;
  double com_max_angular_rate_error_rad_s = 0.25;
  double wheel_max_rate_error_rad_s = 3.0;
  // Posture (lowest priority) and suspension (eq. 31).
  double posture_limit_margin_rad = 0.1;  ///< arm posture kept this far inside the joint limits
  double max_suspension_offset_m = 0.05;  ///< suspension_x_B from its value at ENABLE [m]
  double max_suspension_rate_m_s = 0.2;   ///< its slew [m/s]
  // The hand's force row (docs/controller.md, "Force-regulated hand contact"; docs/daemon.md,
  // "Reference governor").
  /// How fast a regulated push (hand_force_n under kRegulate) may grow from the last governed
  /// one, 0 with the row off or bounding [N/s]; it may fall at once.
  double hand_force_max_rate_n_s = 100.0;
  /// How fast the row's axis hand_force_axis_W may turn from the last governed one [rad/s].
  double hand_force_axis_max_rate_rad_s = 4.0;
};

}  // namespace wbcd
