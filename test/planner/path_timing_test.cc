// Phases placed along the path (docs/planner.md, "Phases placed along the path"): a plan whose
// times are written for one cruise speed keeps every phase boundary at its place along the path
// at another speed, so the door is met with the base where it would have been and the wall is
// washed over the same stretch; a drive that never gets there is refused by name.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "planner/door_plan.h"
#include "planner/drive_profile.h"
#include "planner/wall_plan.h"
#include "test/planner/plan_fixture.h"
#include "wbc/errors.h"

namespace {

using wbcd::planner::DoorPlan;
using wbcd::planner::DoorPlanParams;
using wbcd::planner::DriveProfile;
using wbcd::planner::Path;
using wbcd::planner::WallPlan;
using wbcd::planner::WallPlanParams;
using wbcd::test::Door;
using wbcd::test::DoorParams;
using wbcd::test::DrivePath;
using wbcd::test::Ee0Rel;

TEST(SamePlaceTime, KeepsThePlaceAlongThePath) {
  const DriveProfile one{1.0, 0.5}, two{2.0, 0.5}, half{0.5, 0.5}, still{0.0, 0.5};
  // The same drive: the time exactly as written.
  EXPECT_EQ(one.SamePlaceTime(1.0, 7.0), 7.0);
  // 1 m/s after a 2 s ramp: 6 m at 7 s; at 2 m/s (4 s ramp, 4 m) the base is there at 5 s, at
  // 0.5 m/s (1 s ramp, 0.25 m) at 12.5 s.
  EXPECT_NEAR(two.SamePlaceTime(1.0, 7.0), 5.0, 1e-12);
  EXPECT_NEAR(half.SamePlaceTime(1.0, 7.0), 12.5, 1e-12);
  // Inside both ramps the time is the same (same acceleration).
  EXPECT_NEAR(two.SamePlaceTime(1.0, 1.5), 1.5, 1e-12);
  for (double t : {0.5, 3.0, 7.6, 12.0}) {
    EXPECT_NEAR(two.x(two.SamePlaceTime(1.0, t)), one.x(t), 1e-12) << t;
  }
  // A drive that stands still never gets beyond its start.
  EXPECT_EQ(still.SamePlaceTime(1.0, 7.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(still.SamePlaceTime(1.0, 0.0), 0.0);
}

TEST(DoorPlan, PhasesKeepTheirPlacesAlongThePathAtAnySpeed) {
  const DoorPlanParams p = DoorParams();
  const DoorPlan nominal(DrivePath(1.0), Ee0Rel(), Door(), p);
  // At the speed the times are written for, they are the file's.
  EXPECT_EQ(nominal.params().contact_time_s, p.contact_time_s);
  EXPECT_EQ(nominal.params().push_duration_s, p.push_duration_s);
  for (double v : {0.5, 1.5, 2.0}) {
    const Path path = DrivePath(v);
    const DoorPlan plan(path, Ee0Rel(), Door(), p);
    const DoorPlanParams& q = plan.params();
    // The base is where it was at contact at 1 m/s (6 m), so the hand meets the door at the
    // same place relative to it, and the push, slide and release span the same distances.
    EXPECT_NEAR(path.BaseAt(q.contact_time_s).x() - path.p_WB0.x(), 6.0, 1e-9) << v;
    EXPECT_NEAR(path.drive.x(q.contact_time_s + q.push_duration_s), 6.6, 1e-9) << v;
    EXPECT_NEAR(path.drive.x(q.contact_time_s + q.push_duration_s + q.slide_duration_s), 6.8, 1e-9)
        << v;
    EXPECT_NEAR(q.push_duration_s, 0.6 / v, 1e-9) << v;  // all in cruise at these speeds
    // The hand's pose at contact and at the end of the push is the nominal one.
    EXPECT_LT((plan.At(q.contact_time_s).p - nominal.At(p.contact_time_s).p).norm(), 1e-9) << v;
    const double t_end = q.contact_time_s + q.push_duration_s;
    EXPECT_LT((plan.At(t_end).p - nominal.At(p.contact_time_s + p.push_duration_s).p).norm(), 1e-6)
        << v;
    EXPECT_DOUBLE_EQ(plan.ContactWindow().begin_s, q.contact_time_s);
  }
}

TEST(DoorPlan, RefusesADriveThatNeverReachesTheDoor) {
  try {
    const DoorPlan plan(DrivePath(0.0), Ee0Rel(), Door(), DoorParams());
    ADD_FAILURE() << "a drive standing still was given a door";
  } catch (const wbc::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("never reaches the place of the contact (6.00 m along the path"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("needs speed_m_s > 0"), std::string::npos) << what;
  }
}

// wall.yaml's plan: refused at 1.5 and 2 m/s with its times as given (the window passes the
// wall's end, planner_mission_test), accepted with its phases placed along the path: the hand
// washes x 9.05 to 14.05 m at every speed, in less time.
TEST(WallPlan, PhasesKeepTheirPlacesAlongThePathAtAnySpeed) {
  WallPlanParams p;
  p.face_y_m = 0.65;
  p.wall_x_start_m = 7.5;
  p.wall_x_end_m = 17.0;
  p.times_at_speed_m_s = 1.0;
  for (double v : {0.5, 1.0, 1.5, 2.0}) {
    const Path path = DrivePath(v);
    const WallPlan plan(path, Ee0Rel(), p);
    const WallPlanParams& q = plan.params();
    EXPECT_NEAR(path.drive.x(q.contact_start_s) + p.x_rel_m, 9.05, 1e-9) << v;
    EXPECT_NEAR(path.drive.x(q.contact_end_s) + p.x_rel_m, 14.05, 1e-9) << v;
    EXPECT_NEAR(q.contact_end_s - q.contact_start_s, 5.0 / v, 1e-9) << v;
    EXPECT_EQ(q.stroke_period_s, p.stroke_period_s) << v;  // the arm's period, not the drive's
    EXPECT_DOUBLE_EQ(plan.ContactWindow().end_s, q.contact_end_s) << v;
  }
  try {
    const WallPlan plan(DrivePath(0.0), Ee0Rel(), p);
    ADD_FAILURE() << "a drive standing still was given a wall";
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("wall mission: the drive (speed_m_s 0.00 m/s) never"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
