// The door's release (docs/planner.md, "The door's release"): the hand slides along the face of
// the door it holds, out beyond the free edge, and from there to the retract pose, never through
// the panel: while the plan holds the door the hand's sphere stays on the robot's side of the
// face, and once it lets go the hand stays outside the circle the closing panel sweeps.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "planner/door_plan.h"
#include "test/planner/plan_fixture.h"
#include "wbc/errors.h"

namespace {

using wbcd::planner::DoorPlan;
using wbcd::planner::DoorPlanParams;
using wbcd::planner::Pose;
using wbcd::test::Door;
using wbcd::test::DoorParams;
using wbcd::test::DrivePath;
using wbcd::test::Ee0Rel;

// The hand's centre in the door frame at door angle `angle` (x along the panel from the hinge,
// y: the robot is on the -y side).
Eigen::Vector2d InDoorFrame(const Pose& hand, double angle) {
  const double yaw = Door().closed_yaw_rad + angle;
  const Eigen::Vector2d x_D(std::cos(yaw), std::sin(yaw)), y_D(-std::sin(yaw), std::cos(yaw));
  const Eigen::Vector2d rel = hand.p.head<2>() - Door().hinge_xy_m;
  return Eigen::Vector2d(rel.dot(x_D), rel.dot(y_D));
}

TEST(DoorRelease, SlidesAroundTheFreeEdgeNeverThroughThePanel) {
  for (double v : {1.0, 1.5, 2.0}) {
    const DoorPlanParams p = DoorParams();
    const DoorPlan plan(DrivePath(v), Ee0Rel(), Door(), p);
    const DoorPlanParams& q = plan.params();
    const double t_push = q.contact_time_s + q.push_duration_s;
    const double t_slide = t_push + q.slide_duration_s;
    const double half = 0.5 * Door().thickness_m;
    const double edge = Door().panel_length_m + p.ee_radius_m;
    const auto name = [&](double t) {
      return plan.PhaseNames()[static_cast<std::size_t>(plan.PhaseAt(t))];
    };
    EXPECT_EQ(name(t_push + 0.5 * q.slide_duration_s), "slide") << v;
    EXPECT_EQ(name(t_slide + 0.5 * q.release_duration_s), "release") << v;
    // Slide: on the robot's side of the face of the door at its planned angle, never deeper
    // than the push, the tool axis normal to the face; the door closes to slide_end_angle_rad.
    for (double t = t_push; t < t_slide; t += 1e-3) {
      const double angle = plan.PlannedAngle(t);
      EXPECT_LE(angle, p.open_angle_rad + 1e-12) << t;
      EXPECT_GE(angle, p.slide_end_angle_rad - 1e-12) << t;
      const Pose hand = plan.At(t);
      const Eigen::Vector2d d = InDoorFrame(hand, angle);
      EXPECT_LE(d.y(), -(half + p.ee_radius_m - p.push_depth_m) + 1e-9) << v << " " << t;
      const double yaw = Door().closed_yaw_rad + angle;
      const Eigen::Vector3d y_D(-std::sin(yaw), std::cos(yaw), 0.0);
      EXPECT_NEAR((hand.R * Eigen::Vector3d::UnitX()).dot(y_D), 1.0, 1e-9) << t;
    }
    // At the slide's end the sphere is clear of the free edge ...
    EXPECT_GE(InDoorFrame(plan.At(t_slide), p.slide_end_angle_rad).x(),
              edge + DoorPlan::kEdgeClearanceM - 1e-9)
        << v;
    // ... and from then on outside the circle the closing panel sweeps (its corner at
    // sqrt(L^2 + (thickness/2)^2) from the hinge), whatever the door's angle.
    const double corner = std::hypot(Door().panel_length_m, half);
    for (double t = t_slide; t < t_slide + q.release_duration_s + 1.0; t += 1e-3) {
      const Eigen::Vector2d rel = plan.At(t).p.head<2>() - Door().hinge_xy_m;
      EXPECT_GT(rel.norm() - p.ee_radius_m, corner) << v << " " << t;
    }
  }
}

TEST(DoorRelease, RefusesASlideThatWouldOpenTheDoorFurther) {
  DoorPlanParams p = DoorParams();
  p.slide_end_angle_rad = p.open_angle_rad + 0.1;
  try {
    const DoorPlan plan(DrivePath(), Ee0Rel(), Door(), p);
    ADD_FAILURE() << "a slide opening the door was accepted";
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("slide_end_angle_rad (0.850000 rad) must not exceed"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
