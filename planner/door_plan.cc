#include "planner/door_plan.h"

#include <cmath>
#include <string>

#include "planner/min_jerk.h"
#include "wbc/errors.h"

namespace wbcd::planner {

DoorPlan::DoorPlan(const Path& path, const Pose& ee0_rel, const DoorGeometry& door,
                   const DoorPlanParams& params)
    : path_(path), ee0_rel_(ee0_rel), door_(door), p_(params) {
  const double tc = p_.contact_time_s;
  t_settle_ = tc - p_.settle_duration_s;
  t_reach_ = t_settle_ - p_.reach_duration_s;
  t_push_end_ = tc + p_.push_duration_s;
  t_release_end_ = t_push_end_ + p_.release_duration_s;
  if (t_reach_ < 0.0) {
    throw wbc::ConfigError("door mission: contact_time_s must leave room for reach and settle (" +
                           std::to_string(t_reach_) + " s before the start)");
  }
  if (!(p_.contact_radius_m > 0.0) || p_.contact_radius_m > door_.panel_length_m) {
    throw wbc::ConfigError("door mission: contact_radius_m must be on the panel (0, " +
                           std::to_string(door_.panel_length_m) + "] m");
  }
  const Pose at_contact = OnDoor(0.0, 0.0);
  pre_contact_rel_ = Pose{at_contact.p - path_.BaseAt(tc), at_contact.R};
  const double side = pre_contact_rel_.p.y() > 0.0 ? 1.0 : -1.0;
  retract_rel_.p = Eigen::Vector3d(p_.retract_x_rel_m, pre_contact_rel_.p.y() - side * p_.retract_m,
                                   pre_contact_rel_.p.z());
  retract_rel_.R = OnDoor(p_.open_angle_rad, 0.0).R;  // keeps the hand's last orientation
}

Pose DoorPlan::OnDoor(double angle, double depth) const {
  const double yaw = door_.closed_yaw_rad + angle;
  const Eigen::Vector3d x_D(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d y_D(-std::sin(yaw), std::cos(yaw), 0.0);
  const double off_face = 0.5 * door_.thickness_m + p_.ee_radius_m - depth;
  Pose pose;
  pose.p = Eigen::Vector3d(door_.hinge_xy_m.x(), door_.hinge_xy_m.y(), p_.height_m) +
           p_.contact_radius_m * x_D - off_face * y_D;
  pose.R = ToolFacing(y_D);
  return pose;
}

double DoorPlan::PlannedAngle(double t) const {
  if (t < p_.contact_time_s) return 0.0;
  if (t < t_push_end_) {
    return p_.open_angle_rad * MinJerkAt(t, p_.contact_time_s, p_.push_duration_s);
  }
  return p_.open_angle_rad;
}

Pose DoorPlan::At(double t) const noexcept {
  if (t < t_reach_) return path_.ToWorld(ee0_rel_, t);
  if (t < t_settle_) {
    const double s = MinJerkAt(t, t_reach_, p_.reach_duration_s);
    return path_.ToWorld(Interpolate(ee0_rel_, pre_contact_rel_, s), t);
  }
  if (t < p_.contact_time_s) {
    const double s = MinJerkAt(t, t_settle_, p_.settle_duration_s);
    return Interpolate(path_.ToWorld(pre_contact_rel_, t), OnDoor(0.0, 0.0), s);
  }
  if (t < t_push_end_) {
    // The push depth comes in over the first fifth of the push, with the door still closed.
    const double depth =
        p_.push_depth_m * MinJerkAt(t, p_.contact_time_s, 0.2 * p_.push_duration_s);
    return OnDoor(PlannedAngle(t), depth);
  }
  const double s = MinJerkAt(t, t_push_end_, p_.release_duration_s);
  return Interpolate(OnDoor(p_.open_angle_rad, p_.push_depth_m), path_.ToWorld(retract_rel_, t), s);
}

int DoorPlan::PhaseAt(double t) const noexcept {
  if (t < t_reach_) return 0;
  if (t < t_settle_) return 1;
  if (t < p_.contact_time_s) return 2;
  if (t < t_push_end_) return 3;
  if (t < t_release_end_) return 4;
  return 5;
}

std::vector<std::string> DoorPlan::PhaseNames() const {
  return {"drive", "reach", "settle", "push", "release", "drive_after"};
}

TimeWindow DoorPlan::ContactWindow() const { return {p_.contact_time_s, t_push_end_}; }

}  // namespace wbcd::planner
