#include "planner/door_plan.h"

#include <cmath>
#include <string>

#include "planner/min_jerk.h"
#include "planner/path_timing.h"
#include "wbc/errors.h"

namespace wbcd::planner {

namespace {

// With times_at_speed_m_s > 0: the file's phase boundaries (written for that cruise speed) moved
// to the times the drive is at the same places along the path, and the durations between them
// (door_plan.h, "Timing").
void PlaceAlongThePath(const DriveProfile& drive, DoorPlanParams* p) {
  const double v_ref = p->times_at_speed_m_s;
  // At the speed the times are written for, the file's times exactly (no sums and differences).
  if (!(v_ref > 0.0) || v_ref == drive.speed_m_s) return;
  const double tc = p->contact_time_s;
  RequireDriveReachesContact(drive, v_ref, "door mission", "contact_time_s", tc);
  const double t_settle = drive.SamePlaceTime(v_ref, tc - p->settle_duration_s);
  const double t_reach =
      drive.SamePlaceTime(v_ref, tc - p->settle_duration_s - p->reach_duration_s);
  const double t_contact = drive.SamePlaceTime(v_ref, tc);
  const double t_push = drive.SamePlaceTime(v_ref, tc + p->push_duration_s);
  const double t_slide = drive.SamePlaceTime(v_ref, tc + p->push_duration_s + p->slide_duration_s);
  const double t_release = drive.SamePlaceTime(
      v_ref, tc + p->push_duration_s + p->slide_duration_s + p->release_duration_s);
  p->contact_time_s = t_contact;
  p->reach_duration_s = t_settle - t_reach;
  p->settle_duration_s = t_contact - t_settle;
  p->push_duration_s = t_push - t_contact;
  p->slide_duration_s = t_slide - t_push;
  p->release_duration_s = t_release - t_slide;
}

}  // namespace

DoorPlan::DoorPlan(const Path& path, const Pose& ee0_rel, const DoorGeometry& door,
                   const DoorPlanParams& params)
    : path_(path), ee0_rel_(ee0_rel), door_(door), p_(params) {
  PlaceAlongThePath(path_.drive, &p_);
  const double tc = p_.contact_time_s;
  t_settle_ = tc - p_.settle_duration_s;
  t_reach_ = t_settle_ - p_.reach_duration_s;
  t_push_end_ = tc + p_.push_duration_s;
  t_slide_end_ = t_push_end_ + p_.slide_duration_s;
  t_release_end_ = t_slide_end_ + p_.release_duration_s;
  if (t_reach_ < 0.0) {
    throw wbc::ConfigError("door mission: contact_time_s must leave room for reach and settle (" +
                           std::to_string(t_reach_) + " s before the start)");
  }
  if (!(p_.max_push_force_n >= 0.0)) {
    throw wbc::ConfigError("door mission: max_push_force_n must be >= 0 (0: no bound)");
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
  if (!(p_.slide_end_angle_rad <= p_.open_angle_rad)) {
    throw wbc::ConfigError(
        "door mission: slide_end_angle_rad (" + std::to_string(p_.slide_end_angle_rad) +
        " rad) must not exceed open_angle_rad (" + std::to_string(p_.open_angle_rad) +
        " rad): the slide lets the door close");
  }
  beyond_edge_ = OnFace(p_.slide_end_angle_rad, EdgeRadius(), 0.0);
  retract_rel_.R = beyond_edge_.R;  // keeps the hand's last orientation
}

Pose DoorPlan::OnFace(double angle, double radius, double depth) const {
  const double yaw = door_.closed_yaw_rad + angle;
  const Eigen::Vector3d x_D(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d y_D(-std::sin(yaw), std::cos(yaw), 0.0);
  const double off_face = 0.5 * door_.thickness_m + p_.ee_radius_m - depth;
  Pose pose;
  pose.p = Eigen::Vector3d(door_.hinge_xy_m.x(), door_.hinge_xy_m.y(), p_.height_m) + radius * x_D -
           off_face * y_D;
  pose.R = ToolFacing(y_D);
  return pose;
}

double DoorPlan::EdgeRadius() const {
  return door_.panel_length_m + p_.ee_radius_m + kEdgeClearanceM;
}

Pose DoorPlan::SlideAt(double s) const {
  const double angle = p_.open_angle_rad + s * (p_.slide_end_angle_rad - p_.open_angle_rad);
  const double radius = p_.contact_radius_m + s * (EdgeRadius() - p_.contact_radius_m);
  return OnFace(angle, radius, (1.0 - s) * p_.push_depth_m);
}

double DoorPlan::PlannedAngle(double t) const {
  if (t < p_.contact_time_s) return 0.0;
  if (t < t_push_end_) {
    return p_.open_angle_rad * MinJerkAt(t, p_.contact_time_s, p_.push_duration_s);
  }
  if (t < t_slide_end_) {
    return p_.open_angle_rad + MinJerkAt(t, t_push_end_, p_.slide_duration_s) *
                                   (p_.slide_end_angle_rad - p_.open_angle_rad);
  }
  return p_.slide_end_angle_rad;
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
  if (t < t_slide_end_) {
    // Along the face of the door held open (a straight line in the world, the orientation
    // constant), the depth going out with it: the hand leaves the panel over its free edge.
    const double s = MinJerkAt(t, t_push_end_, p_.slide_duration_s);
    return SlideAt(s);
  }
  // From beyond the free edge to the retract pose: away from the hinge, so never through the
  // panel, which closes inside the hand's radius (docs/planner.md, "The door's release").
  const double s = MinJerkAt(t, t_slide_end_, p_.release_duration_s);
  return Interpolate(beyond_edge_, path_.ToWorld(retract_rel_, t), s);
}

HandForceCommand DoorPlan::ForceAt(double t) const noexcept {
  HandForceCommand c;
  if (!(p_.max_push_force_n > 0.0) || t < p_.contact_time_s || t >= t_push_end_) return c;
  const double yaw = door_.closed_yaw_rad + PlannedAngle(t);
  c.mode = wbc::HandForceMode::kLimit;
  c.axis_W = Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0.0);  // y_D: into the panel
  c.force_n = p_.max_push_force_n;
  return c;
}

int DoorPlan::PhaseAt(double t) const noexcept {
  if (t < t_reach_) return 0;
  if (t < t_settle_) return 1;
  if (t < p_.contact_time_s) return 2;
  if (t < t_push_end_) return 3;
  if (t < t_slide_end_) return 4;
  if (t < t_release_end_) return 5;
  return 6;
}

std::vector<std::string> DoorPlan::PhaseNames() const {
  return {"drive", "reach", "settle", "push", "slide", "release", "drive_after"};
}

TimeWindow DoorPlan::ContactWindow() const { return {p_.contact_time_s, t_push_end_}; }

}  // namespace wbcd::planner
