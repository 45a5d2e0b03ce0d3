#include "planner/wall_plan.h"

#include <cmath>
#include <numbers>
#include <string>

#include "planner/min_jerk.h"
#include "wbc/errors.h"

namespace wbcd::planner {

WallPlan::WallPlan(const Path& path, const Pose& ee0_rel, const WallPlanParams& params)
    : path_(path), ee0_rel_(ee0_rel), p_(params) {
  t_wash_ = p_.contact_start_s - p_.lead_s;
  t_approach_ = t_wash_ - p_.approach_duration_s;
  t_retreat_end_ = p_.contact_end_s + p_.retreat_duration_s;
  if (t_approach_ < 0.0 || !(p_.contact_end_s > p_.contact_start_s)) {
    throw wbc::ConfigError(
        "wall mission: need 0 <= contact_start_s - lead_s - approach_duration_s and "
        "contact_end_s > contact_start_s");
  }
  if (p_.face_y_m == 0.0) throw wbc::ConfigError("wall mission: the wall is on the path (y = 0)");
}

Pose WallPlan::WashRel(double t) const {
  const double side = p_.face_y_m > 0.0 ? 1.0 : -1.0;
  const double amplitude = p_.stroke_amplitude_m * MinJerkAt(t, t_wash_, p_.stroke_period_s);
  const double phase = 2.0 * std::numbers::pi * (t - t_wash_) / p_.stroke_period_s;
  Pose pose;
  // The planned base is at y = 0 (the path), so the face is at face_y_m in the path frame too.
  pose.p = Eigen::Vector3d(p_.x_rel_m, p_.face_y_m - side * (p_.ee_radius_m - p_.push_depth_m),
                           p_.height_m - path_.p_WB0.z() + amplitude * std::sin(phase));
  pose.R = ToolFacing(Eigen::Vector3d(0.0, side, 0.0));
  return pose;
}

Pose WallPlan::At(double t) const noexcept {
  if (t < t_approach_) return path_.ToWorld(ee0_rel_, t);
  if (t < t_wash_) {
    const double s = MinJerkAt(t, t_approach_, p_.approach_duration_s);
    return path_.ToWorld(Interpolate(ee0_rel_, WashRel(t_wash_), s), t);
  }
  if (t < p_.contact_end_s) return path_.ToWorld(WashRel(t), t);
  const double s = MinJerkAt(t, p_.contact_end_s, p_.retreat_duration_s);
  return path_.ToWorld(Interpolate(WashRel(t), ee0_rel_, s), t);
}

int WallPlan::PhaseAt(double t) const noexcept {
  if (t < t_approach_) return 0;
  if (t < t_wash_) return 1;
  if (t < p_.contact_end_s) return 2;
  if (t < t_retreat_end_) return 3;
  return 4;
}

std::vector<std::string> WallPlan::PhaseNames() const {
  return {"drive", "approach", "wash", "retreat", "drive_after"};
}

TimeWindow WallPlan::ContactWindow() const { return {p_.contact_start_s, p_.contact_end_s}; }

}  // namespace wbcd::planner
