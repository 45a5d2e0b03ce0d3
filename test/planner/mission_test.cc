// Missions: the door and wall plans are continuous across their phases, put the end effector
// where the geometry says (on the door's face, at the wall), and Mission::Reference gives
// consistent references (rolling wheels, differentiated end-effector motion, IK posture) without
// allocating. An unreachable plan is refused naming the time.

#include "planner/mission.h"

#include <gtest/gtest.h>

#include <cmath>

#include "daemon/config/config.h"
#include "planner/door_plan.h"
#include "planner/wall_plan.h"
#include "test/planner/plan_fixture.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/controller/controller.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/standing_posture.h"
#include "wbc/errors.h"

namespace {

using wbcd::planner::DoorPlan;
using wbcd::planner::DoorPlanParams;
using wbcd::planner::Path;
using wbcd::planner::Pose;
using wbcd::planner::WallPlan;
using wbcd::planner::WallPlanParams;
using wbcd::test::Door;
using wbcd::test::DoorParams;
using wbcd::test::DrivePath;
using wbcd::test::Ee0Rel;

const std::string kConfig = wbcd::test::kPlanConfig;

// Largest jump of the pose, and of its finite-difference velocity, between samples 1 ms apart:
// a smooth plan moves at most v * dt per sample and its velocity changes at most a * dt.
void ExpectSmooth(const wbcd::planner::EndEffectorPlan& plan, double t_end) {
  const double dt = 1e-3;
  Eigen::Vector3d v_prev = Eigen::Vector3d::Zero();
  for (double t = dt; t < t_end; t += dt) {
    const Pose a = plan.At(t - dt), b = plan.At(t);
    const Eigen::Vector3d v = (b.p - a.p) / dt;
    EXPECT_LT(v.norm(), 3.0) << "t = " << t;                       // [m/s]
    EXPECT_LT(a.R.angularDistance(b.R) / dt, 5.0) << "t = " << t;  // [rad/s]
    if (t > 2 * dt) {
      EXPECT_LT((v - v_prev).norm() / dt, 40.0) << "t = " << t;  // [m/s^2]
    }
    v_prev = v;
  }
}

TEST(DoorPlan, SmoothAcrossPhasesAndOnTheDoorFace) {
  const DoorPlan plan(DrivePath(), Ee0Rel(), Door(), DoorParams());
  ExpectSmooth(plan, 10.0);
  const DoorPlanParams p = DoorParams();
  // At contact the end effector's centre is off the closed panel's robot-side face by its
  // radius, at contact_radius_m from the hinge, and at rest in the world.
  const Pose c = plan.At(p.contact_time_s);
  EXPECT_NEAR(c.p.x(), 6.61 - 0.02 - p.ee_radius_m, 1e-9);
  EXPECT_NEAR(c.p.y(), 0.95 - p.contact_radius_m, 1e-9);
  EXPECT_NEAR(c.p.z(), p.height_m, 1e-9);
  EXPECT_LT((plan.At(p.contact_time_s + 1e-3).p - c.p).norm(), 1e-5);
  // The tool axis points into the panel (+x when closed).
  EXPECT_NEAR((c.R * Eigen::Vector3d::UnitX()).x(), 1.0, 1e-9);
  // At the end of the push the door is planned at open_angle_rad and the reference is
  // push_depth_m inside the rotated face.
  const double t_end = p.contact_time_s + p.push_duration_s - 1e-9;
  EXPECT_NEAR(plan.PlannedAngle(t_end), p.open_angle_rad, 1e-6);
  const Pose e = plan.At(t_end);
  const double yaw = -M_PI / 2 + p.open_angle_rad;
  const Eigen::Vector2d x_D(std::cos(yaw), std::sin(yaw)), y_D(-std::sin(yaw), std::cos(yaw));
  const Eigen::Vector2d rel = e.p.head<2>() - Door().hinge_xy_m;
  EXPECT_NEAR(rel.dot(x_D), p.contact_radius_m, 1e-6);
  EXPECT_NEAR(rel.dot(y_D), -(0.02 + p.ee_radius_m - p.push_depth_m), 1e-6);
  EXPECT_EQ(plan.PhaseNames()[static_cast<std::size_t>(plan.PhaseAt(p.contact_time_s + 0.1))],
            "push");
  EXPECT_DOUBLE_EQ(plan.ContactWindow().begin_s, p.contact_time_s);
}

TEST(DoorPlan, RefusesAContactPointOffThePanelOrTooEarly) {
  DoorPlanParams p = DoorParams();
  p.contact_radius_m = 0.7;  // the panel is 0.55 m long
  EXPECT_THROW(DoorPlan(DrivePath(), Ee0Rel(), Door(), p), wbc::ConfigError);
  p = DoorParams();
  p.contact_time_s = 1.0;  // before reach + settle can happen
  EXPECT_THROW(DoorPlan(DrivePath(), Ee0Rel(), Door(), p), wbc::ConfigError);
}

TEST(WallPlan, SmoothAndPressingOnTheFaceDuringTheWash) {
  WallPlanParams p;
  p.face_y_m = 0.65;
  const WallPlan plan(DrivePath(), Ee0Rel(), p);
  ExpectSmooth(plan, 16.0);
  double z_min = 1e9, z_max = -1e9;
  for (double t = p.contact_start_s; t < p.contact_end_s; t += 0.01) {
    const Pose w = plan.At(t);
    EXPECT_NEAR(w.p.y(), p.face_y_m - (p.ee_radius_m - p.push_depth_m), 1e-9) << t;
    EXPECT_NEAR(w.p.x() - DrivePath().BaseAt(t).x(), p.x_rel_m, 1e-9) << t;
    z_min = std::min(z_min, w.p.z());
    z_max = std::max(z_max, w.p.z());
  }
  EXPECT_NEAR(z_max - z_min, 2.0 * p.stroke_amplitude_m, 0.01);  // the washing strokes
  EXPECT_EQ(plan.PhaseNames()[static_cast<std::size_t>(plan.PhaseAt(12.0))], "wash");
}

// A drive that outruns the wall, or meets it late, is refused naming the first time the contact
// is off it; the wall of config/scenarios/wall.yaml (x 7.5 to 17 m) holds the 1 m/s plan, and a
// wall the window never reaches is no contact at all (the priority benchmark's strokes).
TEST(WallPlan, RefusesAContactWindowTheWallDoesNotSpan) {
  WallPlanParams p;
  p.face_y_m = 0.65;
  p.contact_start_s = 9.6;
  p.contact_end_s = 14.6;
  p.wall_x_start_m = 7.5;
  p.wall_x_end_m = 17.0;
  EXPECT_NO_THROW(WallPlan(DrivePath(), Ee0Rel(), p));
  Path fast = DrivePath();
  fast.drive.speed_m_s = 1.5;  // x(t) = 2.25 + 1.5 (t - 3) from 3 s: the hand at 17 m at 12.53 s
  try {
    WallPlan plan(fast, Ee0Rel(), p);
    ADD_FAILURE() << "a contact past the wall's end was accepted";
  } catch (const wbc::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("past the wall"), std::string::npos) << what;
    EXPECT_NE(what.find("t = 12.54 s"), std::string::npos) << what;
  }
  p.wall_x_start_m = 9.5;  // the hand (8.6 m + 0.45 m at 9.6 s) before the wall's start
  try {
    WallPlan plan(DrivePath(), Ee0Rel(), p);
    ADD_FAILURE() << "a contact before the wall's start was accepted";
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("before the wall"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("t = 9.60 s"), std::string::npos) << e.what();
  }
  p.wall_x_start_m = 50.0;  // never reached in the window: strokes in the air, accepted
  p.wall_x_end_m = 51.0;
  EXPECT_NO_THROW(WallPlan(DrivePath(), Ee0Rel(), p));
}

class MissionTest : public ::testing::Test {
 protected:
  MissionTest() : robot_(wbcd::LoadConfigAndModel(kConfig)), ws_(robot_.model) {
    q0_ = wbc::StandingConfiguration(robot_.model, robot_.config.robot.nominal_posture,
                                     robot_.config.robot.wheel_radius_m);
    start_.p_WG0 = wbc::ComputeCenterOfMass(robot_.model, q0_, wbc::BodySubset::kQuadruped, &ws_);
    wbc::ForwardKinematics(robot_.model, q0_, &ws_);
    const wbc::RigidTransform X =
        wbc::FramePose(robot_.model, ws_, robot_.model.FindFrame("arm_ee"));
    start_.X_WE0 = Pose{X.translation(), Eigen::Quaterniond(X.rotation())};
    start_.posture = robot_.config.robot.nominal_posture;
  }
  Pose Ee0() const { return Pose{start_.X_WE0.p - q0_.head<3>(), start_.X_WE0.R}; }
  wbcd::LoadedRobot robot_;
  wbc::Workspace ws_;
  Eigen::VectorXd q0_;
  wbcd::planner::MissionStart start_;
};

TEST_F(MissionTest, DoorReferencesAreConsistentAndAllocationFree) {
  const Path path = DrivePath();
  wbcd::planner::Mission mission(robot_.model, path, start_,
                                 std::make_unique<DoorPlan>(path, Ee0(), Door(), DoorParams()));
  mission.CheckReach(10.0);  // the door mission of config/scenarios/door.yaml is reachable
  wbc::ControllerSetup setup;
  setup.config = robot_.config.controller;
  const wbc::Controller controller(robot_.model, setup);
  wbc::ControllerReference ref = controller.MakeReference();
  wbc::ControllerReference ref_next = controller.MakeReference();

  for (double t : {1.0, 5.5, 7.3, 8.5}) {
    mission.Reference(t, &ref);
    mission.Reference(t + 1e-3, &ref_next);
    // Rolling without slip: wheel rate * r = the CoM's planned speed.
    EXPECT_NEAR(ref.qd_wheel(0) * 0.1, ref.v_WG.x(), 1e-12) << t;
    EXPECT_NEAR((ref.p_WG.z()), start_.p_WG0.z(), 1e-12) << t;  // constant CoM height
    // The end-effector velocity is the derivative of its position.
    EXPECT_LT(((ref_next.p_WE - ref.p_WE) / 1e-3 - 0.5 * (ref.v_WE + ref_next.v_WE)).norm(), 1e-3)
        << t;
    // The posture's arm entries put the end effector at its target.
    EXPECT_TRUE(mission.last_ik().converged) << t;
  }
  wbcd::test::NoAllocGuard guard;
  mission.Reference(7.25, &ref);
  EXPECT_EQ(guard.count(), 0);
}

// door.yaml's plan, its phases placed along the path (docs/planner.md), passes the reach check
// from 0.5 to 2 m/s; with its times as given (the contact at 7 s) it is refused at 1.5 m/s in
// the reach, the base already 2.25 m past where the file meant it to be.
TEST_F(MissionTest, DoorPlanIsReachableAtEveryDriveSpeed) {
  for (double v : {0.5, 1.0, 1.5, 2.0}) {
    const Path path = wbcd::test::DrivePath(v);
    wbcd::planner::Mission mission(robot_.model, path, start_,
                                   std::make_unique<DoorPlan>(path, Ee0(), Door(), DoorParams()));
    EXPECT_NO_THROW(mission.CheckReach(v < 1.0 ? 16.0 : 10.0)) << v;
  }
  DoorPlanParams as_given = DoorParams();
  as_given.times_at_speed_m_s = 0.0;
  const Path fast = wbcd::test::DrivePath(1.5);
  wbcd::planner::Mission mission(robot_.model, fast, start_,
                                 std::make_unique<DoorPlan>(fast, Ee0(), Door(), as_given));
  const wbcd::planner::ReachCheck c = mission.SampleReach(10.0, 0.01);
  EXPECT_TRUE(c.failed);
  EXPECT_EQ(
      mission.plan()
          .PhaseNames()[static_cast<std::size_t>(mission.plan().PhaseAt(c.first_failure_time_s))],
      "reach");
}

TEST_F(MissionTest, UnreachablePlanIsRefusedNamingTheTime) {
  const Path path = DrivePath();
  WallPlanParams p;
  p.face_y_m = 2.0;  // the wall is 2 m away: the arm reaches 0.87 m
  wbcd::planner::Mission mission(robot_.model, path, start_,
                                 std::make_unique<WallPlan>(path, Ee0(), p));
  // The first sample beyond the tolerances is named before the worst one, and it is earlier.
  const wbcd::planner::ReachCheck c = mission.SampleReach(16.0, 0.01);
  ASSERT_TRUE(c.failed);
  EXPECT_GT(c.first_position_error_m, 2e-3);
  EXPECT_LE(c.first_failure_time_s, c.worst_time_s);
  EXPECT_LE(c.first_position_error_m, c.worst_position_error_m);
  try {
    mission.CheckReach(16.0);
    FAIL() << "an unreachable plan was accepted";
  } catch (const wbc::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot reach the end-effector target from t = " +
                        std::to_string(c.first_failure_time_s) + " s (phase "),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("the worst at t = " + std::to_string(c.worst_time_s)), std::string::npos)
        << what;
  }
}

TEST_F(MissionTest, TheFirstUnreachableSampleComesBeforeTheWorstOne) {
  // A wall that is reachable at first contact and recedes: with the wall 1.2 m away the arm
  // falls short as soon as the approach needs more than its reach, well before the worst.
  const Path path = DrivePath();
  WallPlanParams p;
  p.face_y_m = 1.0;
  wbcd::planner::Mission mission(robot_.model, path, start_,
                                 std::make_unique<WallPlan>(path, Ee0(), p));
  const wbcd::planner::ReachCheck c = mission.SampleReach(16.0, 0.01);
  ASSERT_TRUE(c.failed);
  EXPECT_LT(c.first_position_error_m, c.worst_position_error_m);
  EXPECT_LT(c.first_failure_time_s, c.worst_time_s);
}

}  // namespace
