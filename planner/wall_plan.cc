#include "planner/wall_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "planner/min_jerk.h"
#include "planner/path_timing.h"
#include "wbc/errors.h"

namespace wbcd::planner {
namespace {

// With times_at_speed_m_s > 0: the file's phase boundaries (written for that cruise speed) moved
// to the times the drive is at the same places along the path (wall_plan.h, "Timing").
void PlaceAlongThePath(const DriveProfile& drive, WallPlanParams* p) {
  const double v_ref = p->times_at_speed_m_s;
  // At the speed the times are written for, the file's times exactly (no sums and differences).
  if (!(v_ref > 0.0) || v_ref == drive.speed_m_s) return;
  RequireDriveReachesContact(drive, v_ref, "wall mission", "contact_start_s", p->contact_start_s);
  const double t_wash = drive.SamePlaceTime(v_ref, p->contact_start_s - p->lead_s);
  const double t_approach =
      drive.SamePlaceTime(v_ref, p->contact_start_s - p->lead_s - p->approach_duration_s);
  const double t_start = drive.SamePlaceTime(v_ref, p->contact_start_s);
  const double t_end = drive.SamePlaceTime(v_ref, p->contact_end_s);
  const double t_retreat = drive.SamePlaceTime(v_ref, p->contact_end_s + p->retreat_duration_s);
  p->contact_start_s = t_start;
  p->contact_end_s = t_end;
  p->lead_s = t_start - t_wash;
  p->approach_duration_s = t_wash - t_approach;
  p->retreat_duration_s = t_retreat - t_end;
}

}  // namespace

WallPlan::WallPlan(const Path& path, const Pose& ee0_rel, const WallPlanParams& params)
    : path_(path), ee0_rel_(ee0_rel), p_(params) {
  PlaceAlongThePath(path_.drive, &p_);
  t_wash_ = p_.contact_start_s - p_.lead_s;
  t_approach_ = t_wash_ - p_.approach_duration_s;
  t_retreat_end_ = p_.contact_end_s + p_.retreat_duration_s;
  if (t_approach_ < 0.0 || !(p_.contact_end_s > p_.contact_start_s)) {
    throw wbc::ConfigError(
        "wall mission: need 0 <= contact_start_s - lead_s - approach_duration_s and "
        "contact_end_s > contact_start_s");
  }
  if (!(p_.normal_force_n >= 0.0) || !(p_.force_ramp_s > 0.0)) {
    throw wbc::ConfigError("wall mission: need normal_force_n >= 0 and force_ramp_s > 0");
  }
  if (p_.face_y_m == 0.0) throw wbc::ConfigError("wall mission: the wall is on the path (y = 0)");
  // The contact must be on the wall: the hand's x from contact_start_s to contact_end_s (every
  // 10 ms and at the end; the drive only moves forwards) within the wall's extent. A window the
  // run never reaches the wall in (the whole window before its start: the priority benchmark's
  // strokes in the air, config/scenarios/priority_stroke.yaml) is left alone.
  const double x_first = path_.BaseAt(p_.contact_start_s).x() + p_.x_rel_m;
  const double x_last = path_.BaseAt(p_.contact_end_s).x() + p_.x_rel_m;
  if (x_last < p_.wall_x_start_m) return;
  for (double t = p_.contact_start_s;; t = std::min(t + 0.01, p_.contact_end_s)) {
    const double x = path_.BaseAt(t).x() + p_.x_rel_m;
    if (x < p_.wall_x_start_m || x > p_.wall_x_end_m) {
      char text[320];
      std::snprintf(text, sizeof text,
                    "wall mission: the end effector's contact (x = %.3f m at t = %.2f s) is %s "
                    "the wall (x %.2f to %.2f m) inside the contact window %.2f-%.2f s; at the "
                    "drive's %.2f m/s the window needs the wall from x = %.2f to %.2f m",
                    x, t, x < p_.wall_x_start_m ? "before" : "past", p_.wall_x_start_m,
                    p_.wall_x_end_m, p_.contact_start_s, p_.contact_end_s, path_.drive.speed_m_s,
                    x_first, x_last);
      throw wbc::ConfigError(text);
    }
    if (t >= p_.contact_end_s) break;
  }
}

Pose WallPlan::WashRel(double t) const {
  const double side = p_.face_y_m > 0.0 ? 1.0 : -1.0;
  const double amplitude = p_.stroke_amplitude_m * MinJerkAt(t, t_wash_, p_.stroke_period_s);
  const double phase = 2.0 * std::numbers::pi * (t - t_wash_) / p_.stroke_period_s;
  Pose pose;
  // The planned base is at y = 0 (the path), so the face is at face_y_m in the path frame too.
  // With the force row the pose touches the face (the row does the pressing): the approach
  // does not press by position before the row starts.
  const double depth = p_.normal_force_n > 0.0 ? 0.0 : p_.push_depth_m;
  pose.p = Eigen::Vector3d(p_.x_rel_m, p_.face_y_m - side * (p_.ee_radius_m - depth),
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

HandForceCommand WallPlan::ForceAt(double t) const noexcept {
  HandForceCommand c;
  if (!(p_.normal_force_n > 0.0) || t < t_wash_ || t >= p_.contact_end_s) return c;
  c.mode = wbc::HandForceMode::kRegulate;
  c.axis_W = Eigen::Vector3d(0.0, p_.face_y_m > 0.0 ? 1.0 : -1.0, 0.0);
  c.force_n = p_.normal_force_n * MinJerkAt(t, t_wash_, p_.force_ramp_s);
  return c;
}

TimeWindow WallPlan::ContactWindow() const { return {p_.contact_start_s, p_.contact_end_s}; }

}  // namespace wbcd::planner
