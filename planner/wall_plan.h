#pragma once
// The wall mission's arm (paper sec. 4.1, Fig. 5b and 6(2c)): while the robot drives along a
// wall beside its path (and over the bumps of the terrain), the end effector presses on the
// wall and washes it with vertical strokes from contact_start_s to contact_end_s.
//
// The wall's face is the plane y = face_y_m facing the path (the wall is on the side of the sign
// of face_y_m). In the path frame the end effector sits at x_rel_m ahead of the planned base,
// push_depth_m beyond the face (so the arm's impedance presses), its x axis pointing into the
// wall, at height_m + stroke(t).
//
// Phases (t_s = contact_start_s - lead_s, t_e = contact_end_s):
//   drive     [0, t_s - approach)          the initial pose carried along the path
//   approach  [t_s - approach, t_s)        blend to the wall pose (contact begins near its end)
//   wash      [t_s, t_e)                   strokes z = height + A(t) sin(2 pi (t - t_s) / T),
//                                          A ramped in over one stroke period
//   retreat   [t_e, t_e + retreat)         blend back to the initial pose
//   drive     after
// lead_s makes the contact start before contact_start_s, where the metrics window begins.
//
// Force (normal_force_n > 0; docs/planner.md, "Force in the contact directions"): over the wash
// the hand's force row regulates the push into the wall (axis: the wall's inward normal, world
// y towards the wall), ramped from 0 to normal_force_n by a minimum-jerk blend over
// force_ramp_s from the wash's start; the pose's normal component is then not tracked. With 0
// the wash presses by push_depth_m alone (motion control in every direction).
//
// Timing: with times_at_speed_m_s > 0 the times above are those of a drive at that cruise speed,
// and every phase boundary is moved to the time at which the actual drive is at the same place
// along the path (DriveProfile::SamePlaceTime): the hand washes the same stretch of the wall at
// any speed, in less time at a faster drive; the strokes keep their period (the arm's, not the
// drive's). With 0 the times are the file's (docs/planner.md, "Phases placed along the path").

#include <limits>

#include "planner/end_effector_plan.h"

namespace wbcd::planner {

struct WallPlanParams {
  double face_y_m = 0.7;             ///< the wall's face (from the world) [m]
  double contact_start_s = 9.6;      ///< contact must hold from here [s]
  double contact_end_s = 14.6;       ///< ... to here [s]
  double lead_s = 0.3;               ///< the wash phase starts this much earlier [s]
  double approach_duration_s = 1.5;  ///< [s]
  double retreat_duration_s = 1.0;   ///< [s]
  double x_rel_m = 0.45;             ///< end effector ahead of the planned base [m]
  double height_m = 0.8;             ///< centre of the strokes, world z [m]
  double push_depth_m = 0.02;        ///< reference beyond the face [m]
  double stroke_amplitude_m = 0.08;  ///< [m]
  double stroke_period_s = 1.25;     ///< [s]
  double ee_radius_m = 0.04;         ///< radius of the end effector's sphere [m]
  double normal_force_n = 0.0;       ///< push regulated over the wash; 0: by position [N]
  double force_ramp_s = 0.3;         ///< the push's ramp from the wash's start [s]
  /// The wall's extent along x (from the world; unbounded when the world has no wall) [m]. The
  /// hand's planned x over [contact_start_s, contact_end_s] must stay on it.
  double wall_x_start_m = -std::numeric_limits<double>::infinity();
  double wall_x_end_m = std::numeric_limits<double>::infinity();
  /// The cruise speed the times above are written for [m/s]; 0: the times as given (Timing).
  double times_at_speed_m_s = 0.0;
};

class WallPlan final : public EndEffectorPlan {
 public:
  /// Throws wbc::ConfigError if the phases do not fit in order after t = 0, or if the hand's
  /// planned x leaves the wall's extent during the contact window (the drive outruns the wall,
  /// or meets it late: the first time, named). A window wholly before the wall's start is
  /// accepted (the hand strokes in the air: the priority benchmark).
  WallPlan(const Path& path, const Pose& ee0_rel, const WallPlanParams& params);

  Pose At(double t) const noexcept override;
  int PhaseAt(double t) const noexcept override;
  std::vector<std::string> PhaseNames() const override;
  TimeWindow ContactWindow() const override;
  HandForceCommand ForceAt(double t) const noexcept override;
  /// The phases' times as run: the file's, or placed along the path.
  const WallPlanParams& params() const { return p_; }

 private:
  Pose WashRel(double t) const;  // the wash pose in the path frame

  Path path_;
  Pose ee0_rel_;
  WallPlanParams p_;
  double t_approach_ = 0.0, t_wash_ = 0.0, t_retreat_end_ = 0.0;
};

}  // namespace wbcd::planner
