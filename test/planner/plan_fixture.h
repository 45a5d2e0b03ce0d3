#pragma once
// The world and plans of the planner tests: the drive, the door and the door plan of
// config/scenarios/door.yaml, the initial end-effector pose of the nominal posture.

#include <Eigen/Core>
#include <string>

#include "daemon/config/config.h"
#include "planner/door_plan.h"
#include "planner/end_effector_plan.h"
#include "wbc/dynamics/standing_posture.h"

namespace wbcd::test {

inline const std::string kPlanConfig = std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml";

// Where the standing start puts the base [m].
inline double BaseHeight() {
  static const double h = [] {
    const wbcd::LoadedRobot r = wbcd::LoadConfigAndModel(kPlanConfig);
    return wbc::StandingStartHeightM(r.model, r.config.robot.nominal_posture,
                                     r.config.robot.wheel_radius_m);
  }();
  return h;
}

// door.yaml's drive: 0.5 m/s^2 to `speed_m_s`.
inline planner::Path DrivePath(double speed_m_s = 1.0) {
  planner::Path path;
  path.drive.speed_m_s = speed_m_s;
  path.drive.accel_m_s2 = 0.5;
  path.p_WB0 = Eigen::Vector3d(0.0, 0.0, BaseHeight());
  return path;
}

// The initial pose of the nominal posture: 0.99 m ahead, 0.126 m above the base.
inline planner::Pose Ee0Rel() {
  return planner::Pose{Eigen::Vector3d(0.9925, 0.0, 0.1259), Eigen::Quaterniond::Identity()};
}

inline planner::DoorGeometry Door() {
  planner::DoorGeometry d;
  d.hinge_xy_m = Eigen::Vector2d(6.61, 0.95);
  d.panel_length_m = 0.55;
  d.thickness_m = 0.04;
  return d;
}

// door.yaml's door_mission.
inline planner::DoorPlanParams DoorParams() {
  planner::DoorPlanParams p;
  p.contact_radius_m = 0.5;
  p.push_duration_s = 0.6;
  p.slide_duration_s = 0.2;
  p.slide_end_angle_rad = 0.5;
  p.release_duration_s = 0.7;
  p.retract_m = 0.1;
  p.retract_x_rel_m = 0.4;
  p.times_at_speed_m_s = 1.0;
  return p;
}

}  // namespace wbcd::test
