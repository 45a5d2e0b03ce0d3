#pragma once
// The straight drive of every mission (paper sec. 4.1: "the robot reference is set as a straight
// line in the robot forward direction"): along world x from standstill to speed_m_s at a
// constant acceleration, then constant speed. The planned base path is p_WB0 + (x(t), 0, 0) with
// the initial orientation; the missions define the arm's targets relative to it.

namespace wbcd::planner {

struct DriveProfile {
  double speed_m_s = 0.0;   ///< cruise speed [m/s]
  double accel_m_s2 = 0.5;  ///< ramp acceleration [m/s^2], > 0
  double ramp_s() const { return speed_m_s / accel_m_s2; }
  double a(double t) const { return t < ramp_s() ? accel_m_s2 : 0.0; }            ///< [m/s^2]
  double v(double t) const { return t < ramp_s() ? accel_m_s2 * t : speed_m_s; }  ///< [m/s]
  double x(double t) const;  ///< distance driven at t [m]
  /// The time at which the path reaches x [m] (x >= 0).
  double TimeAt(double x) const;
  /// The time at which this drive has covered the distance a drive at `reference_speed_m_s` (the
  /// same acceleration) covers by `t_reference_s`: a plan's phase boundary written for one cruise
  /// speed, kept at its place along the path at this one (docs/planner.md, "Phases placed along
  /// the path") [s]. Infinite when this drive never gets there (speed 0 beyond the start).
  double SamePlaceTime(double reference_speed_m_s, double t_reference_s) const;
};

}  // namespace wbcd::planner
