// The issue-6 world objects in Bullet: parameter validation, the bump's shape, the closed loop
// driving over a bump, the door's spring and a robot pushing it open, and the end-effector
// sphere pressed against the wall (its force checked against the statics of the arm).

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "daemon/config/controller_setup.h"
#include "estimation/state_from_sensors.h"
#include "scenario/closed_loop.h"
#include "sim_backend/sim_backend.h"
#include "test/sim_backend/sim_test_util.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/rnea.h"
#include "wbc/errors.h"

namespace {

using wbcd::sim::BumpParams;
using wbcd::sim::ContactObject;
using wbcd::sim::DoorParams;
using wbcd::sim::SimWorld;
using wbcd::sim::SimWorldParams;
using wbcd::sim::WallParams;
using wbcd::sim::WheelCollider;

const wbcd::LoadedRobot& Robot() {
  static const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(wbcd::test::kSimConfig);
  return robot;
}

// Expects SimWorld(params) to throw a ConfigError whose message contains `name`.
void ExpectConfigError(const SimWorldParams& params, const std::string& name) {
  try {
    SimWorld world(Robot().model, params);
    ADD_FAILURE() << "no error for " << name;
  } catch (const wbc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(WorldObjectsTest, EveryNewParameterIsValidated) {
  const auto with = [](const std::function<void(SimWorldParams*)>& edit) {
    SimWorldParams p;
    edit(&p);
    return p;
  };
  ExpectConfigError(with([](auto* p) {
                      p->bumps = {BumpParams{}, BumpParams{.height_m = -0.01}};
                    }),
                    "bumps[1].height_m");
  ExpectConfigError(with([](auto* p) { p->bumps = {BumpParams{.length_m = 0.0}}; }),
                    "bumps[0].length_m");
  ExpectConfigError(with([](auto* p) { p->bumps = {BumpParams{.x_center_m = std::nan("")}}; }),
                    "bumps[0].x_center_m");
  ExpectConfigError(with([](auto* p) { p->bumps = {BumpParams{.half_width_m = -1.0}}; }),
                    "bumps[0].half_width_m");
  const auto door = [&](const std::function<void(DoorParams*)>& edit) {
    return with([&](SimWorldParams* p) {
      p->door = DoorParams{};
      edit(&*p->door);
    });
  };
  ExpectConfigError(door([](auto* d) { d->hinge_xy.y() = INFINITY; }), "door.hinge_xy.y");
  ExpectConfigError(door([](auto* d) { d->closed_yaw_rad = std::nan(""); }), "door.closed_yaw_rad");
  ExpectConfigError(door([](auto* d) { d->panel_length_m = 0.0; }), "door.panel_length_m");
  ExpectConfigError(door([](auto* d) { d->panel_height_m = -1.0; }), "door.panel_height_m");
  ExpectConfigError(door([](auto* d) { d->thickness_m = 0.0; }), "door.thickness_m");
  ExpectConfigError(door([](auto* d) { d->panel_bottom_z_m = -0.1; }), "door.panel_bottom_z_m");
  ExpectConfigError(door([](auto* d) { d->mass_kg = 0.0; }), "door.mass_kg");
  ExpectConfigError(door([](auto* d) { d->stiffness_nm_per_rad = -1.0; }),
                    "door.stiffness_nm_per_rad");
  ExpectConfigError(door([](auto* d) { d->damping_nms_per_rad = std::nan(""); }),
                    "door.damping_nms_per_rad");
  ExpectConfigError(door([](auto* d) { d->friction = -0.1; }), "door.friction");
  const auto wall = [&](const std::function<void(WallParams*)>& edit) {
    return with([&](SimWorldParams* p) {
      p->wall = WallParams{};
      edit(&*p->wall);
    });
  };
  ExpectConfigError(wall([](auto* w) { w->x_end_m = w->x_start_m; }), "wall.x_end_m");
  ExpectConfigError(wall([](auto* w) { w->x_start_m = std::nan(""); }), "wall.x_start_m");
  ExpectConfigError(wall([](auto* w) { w->face_y_m = 0.0; }), "wall.face_y_m");
  ExpectConfigError(wall([](auto* w) { w->thickness_m = 0.0; }), "wall.thickness_m");
  ExpectConfigError(wall([](auto* w) { w->height_m = -1.0; }), "wall.height_m");
  ExpectConfigError(wall([](auto* w) { w->friction = INFINITY; }), "wall.friction");
  ExpectConfigError(with([](auto* p) { p->ee_radius_m = 0.0; }), "ee_radius_m");
  ExpectConfigError(with([](auto* p) { p->ee_friction = -1.0; }), "ee_friction");
  ExpectConfigError(with([](auto* p) { p->ee_frame = "no_such_frame"; }), "ee_frame");
}

// The Bullet shapes are where the parameters say: the bump's profile and the wall's face, by
// ray casts straight down.
TEST(WorldObjectsTest, TerrainHeightFollowsTheBumpProfileAndTheWall) {
  SimWorldParams p;
  p.bumps = {BumpParams{.x_center_m = 1.0, .height_m = 0.04, .length_m = 0.6},
             BumpParams{.x_center_m = -2.0, .height_m = 0.03, .length_m = 0.4}};
  p.wall = WallParams{
      .x_start_m = 3.0, .x_end_m = 4.0, .face_y_m = -0.6, .thickness_m = 0.2, .height_m = 1.5};
  const SimWorld world(Robot().model, p);
  for (const BumpParams& b : p.bumps) {
    for (double u = -0.6; u <= 0.6; u += 0.05) {
      const double x = b.x_center_m + u * b.length_m;
      for (double y : {-2.9, 0.0, 1.3}) {
        EXPECT_NEAR(world.TerrainHeight(x, y), b.Height(x), 1e-4) << "x " << x << " y " << y;
      }
    }
    EXPECT_DOUBLE_EQ(b.Height(b.x_center_m), b.height_m);
  }
  EXPECT_NEAR(world.TerrainHeight(3.5, -0.7), 1.5, 1e-9);   // on the wall
  EXPECT_NEAR(world.TerrainHeight(3.5, -0.59), 0.0, 1e-9);  // just beside its face
  EXPECT_NEAR(world.TerrainHeight(3.5, -0.81), 0.0, 1e-9);  // just behind it
  EXPECT_EQ(world.ee_contact().object, ContactObject::kNone);
}

// Heights of the four wheel centres [m] at the world's true state.
std::array<double, 4> WheelCentreHeights(const SimWorld& world, wbc::Workspace* ws) {
  const wbc::Model& model = world.model();
  Eigen::VectorXd q, v;
  world.GetState(&q, &v);
  wbc::ForwardKinematics(model, q, ws);
  std::array<double, 4> z{};
  for (int k = 0; k < 4; ++k) {
    const int body = model.FindJoint(world.params().wheel_joints[static_cast<std::size_t>(k)]);
    z[static_cast<std::size_t>(k)] = ws->X_WB[static_cast<std::size_t>(body)].translation().z();
  }
  return z;
}

wbcd::sim::ClosedLoopSetup DriveSetup(double speed_m_s, double accel_m_s2) {
  const wbcd::LoadedRobot& robot = Robot();
  wbcd::sim::ClosedLoopSetup setup;
  setup.controller = wbcd::ControllerSetupFrom(robot.config);
  setup.nominal_posture = robot.config.robot.nominal_posture;
  setup.backend.initial_q = wbcd::test::NominalStandingQ(robot);
  setup.backend.world.wheel_radius_m = robot.config.robot.wheel_radius_m;
  setup.drive = wbcd::planner::DriveProfile{speed_m_s, accel_m_s2};
  return setup;
}

struct BumpRun {
  std::array<double, 4> wheel_rise_max{};  // max wheel-centre height above its start [m]
  double tilt_max = 0.0;                   // [rad]
  double base_z_min = 1e9;                 // [m]
  double final_x = 0.0;                    // base x at the end [m]
  int failures = 0;                        // controller ticks not kOk
  int contact_lost = 0;                    // ticks with a wheel off the ground
  double force_ratio_max = 0.0;            // max wheel normal force / its value at the start
};

// The closed-loop drive of ClosedLoop over one 4 cm bump across the path, at 1 m/s.
BumpRun DriveOverBump(WheelCollider collider) {
  wbcd::sim::ClosedLoopSetup setup = DriveSetup(1.0, 1.0);
  setup.backend.world.wheel_collider = collider;
  const BumpParams bump{.x_center_m = 1.0, .height_m = 0.04, .length_m = 0.6};
  setup.backend.world.bumps = {bump};
  wbcd::sim::ClosedLoop loop(Robot().model, setup);
  wbc::Workspace ws(Robot().model);
  const std::array<double, 4> z0 = WheelCentreHeights(loop.backend().world(), &ws);
  BumpRun run;
  wbcd::sim::TickRecord rec;
  std::array<double, 4> fn0{};
  // x(t) = 0.5 + (t - 1) m: the hind wheels (0.37 m behind the base) leave the bump
  // (x = 1.3 m + the wheel radius) at base x = 1.77 m, t = 2.27 s.
  for (int k = 0; k < 2600; ++k) {
    if (!loop.Step(&rec)) {
      ADD_FAILURE() << "the loop broke at t = " << rec.t_s;
      break;
    }
    if (rec.status != wbc::ControllerStatus::kOk) ++run.failures;
    if (rec.wheels_in_contact < 4) ++run.contact_lost;
    if (k == 100) fn0 = rec.normal_force_n;  // settled on flat ground
    for (std::size_t w = 0; w < 4 && k > 100; ++w) {
      run.force_ratio_max = std::max(run.force_ratio_max, rec.normal_force_n[w] / fn0[w]);
    }
    const std::array<double, 4> z = WheelCentreHeights(loop.backend().world(), &ws);
    for (std::size_t w = 0; w < 4; ++w) {
      run.wheel_rise_max[w] = std::max(run.wheel_rise_max[w], z[w] - z0[w]);
    }
    run.tilt_max = std::max(run.tilt_max, rec.tilt_rad);
    run.base_z_min = std::min(run.base_z_min, rec.base_z_m);
  }
  Eigen::VectorXd q, v;
  loop.backend().world().GetState(&q, &v);
  run.final_x = q(0);
  std::printf(
      "bump (%s wheels): wheel rise max %.4f %.4f %.4f %.4f m, tilt max %.4f rad, base z "
      "min %.4f m, final x %.3f m, controller failures %d, contact lost %d ticks, wheel normal "
      "force max %.2f x its start\n",
      collider == WheelCollider::kSphere ? "sphere" : "cylinder", run.wheel_rise_max[0],
      run.wheel_rise_max[1], run.wheel_rise_max[2], run.wheel_rise_max[3], run.tilt_max,
      run.base_z_min, run.final_x, run.failures, run.contact_lost, run.force_ratio_max);
  return run;
}

void ExpectCrossedTheBump(const BumpRun& run) {
  // Every wheel centre rose by the bump's height (4 cm; the soft contact sinks a millimetre or
  // two, and a bounce may add a little), and the robot stayed up and went on.
  for (std::size_t w = 0; w < 4; ++w) EXPECT_NEAR(run.wheel_rise_max[w], 0.04, 0.004) << w;
  EXPECT_EQ(run.failures, 0);
  // The crest's curvature (2.2 1/m) at 1 m/s needs 1.8 m/s^2 < g: the wheels never leave it.
  EXPECT_EQ(run.contact_lost, 0);
  // No impact at the foot (smooth profile) and no one-step force glitches at the polyline's
  // vertices: measured 1.6 (a heightfield gave 2.3 to 2.8).
  EXPECT_LT(run.force_ratio_max, 2.0);
  EXPECT_LT(run.tilt_max, 0.1);  // the paper: base pitch within 0.09 rad over bumps
  EXPECT_GT(run.base_z_min, 0.5);
  EXPECT_GT(run.final_x, 2.0);
}

TEST(WorldObjectsTest, ClosedLoopDrivesOverABumpOnSphereWheels) {
  ExpectCrossedTheBump(DriveOverBump(WheelCollider::kSphere));
}

TEST(WorldObjectsTest, ClosedLoopDrivesOverABumpOnCylinderWheels) {
  ExpectCrossedTheBump(DriveOverBump(WheelCollider::kCylinder));
}

// The door alone (the robot lies far from it): a constant opening torque holds it at
// torque / stiffness, the spring closes it again, and the angle's sign is DoorParams'.
TEST(WorldObjectsTest, DoorSpringHoldsTorqueOverStiffnessAndCloses) {
  SimWorldParams p;
  p.door = DoorParams{.hinge_xy = Eigen::Vector2d(6.0, 0.8),
                      .stiffness_nm_per_rad = 20.0,
                      .damping_nms_per_rad = 5.0};
  SimWorld world(Robot().model, p);
  Eigen::VectorXd q = wbcd::test::NominalStandingQ(Robot(), 0.0);
  world.SetState(q, Eigen::VectorXd::Zero(Robot().model.nv()));
  EXPECT_EQ(world.door_angle_rad(), 0.0);
  // I = m (L^2 / 3 + t^2 / 12) = 2.13 kg m^2 about the hinge: w_n = 3.1 rad/s, damping ratio
  // 0.38, settled to 1e-3 within 5 s.
  const double torque = 10.0;
  world.SetDoorExternalTorque(torque);
  double peak = 0.0;
  for (int k = 0; k < 5000; ++k) {
    world.Step();
    peak = std::max(peak, world.door_angle_rad());
  }
  EXPECT_NEAR(world.door_angle_rad(), torque / 20.0, 0.002);
  EXPECT_NEAR(world.door_rate_rad_s(), 0.0, 0.01);
  // The step response's overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 27 % checks the spring,
  // the damper and the panel's inertia together.
  const double inertia = 10.0 * (0.8 * 0.8 / 3.0 + 0.04 * 0.04 / 12.0);
  const double zeta = 5.0 / (2.0 * std::sqrt(20.0 * inertia));
  EXPECT_NEAR(peak, torque / 20.0 * (1.0 + std::exp(-M_PI * zeta / std::sqrt(1.0 - zeta * zeta))),
              0.005);
  world.SetDoorExternalTorque(0.0);
  for (int k = 0; k < 5000; ++k) world.Step();
  EXPECT_NEAR(world.door_angle_rad(), 0.0, 0.002);
  // A negative torque turns it the other way: the sign is the torque's about +z.
  world.SetDoorExternalTorque(-4.0);
  for (int k = 0; k < 5000; ++k) world.Step();
  EXPECT_NEAR(world.door_angle_rad(), -0.2, 0.002);
  std::printf("door: static angle %.5f rad for -4 N m at 20 N m/rad (expected -0.2), peak %.3f\n",
              world.door_angle_rad(), peak);
}

// The closed-loop drive along +x meets a door hanging across the robot's left side: the robot
// pushes it open to positive angles (DoorParams' convention) and stays up.
TEST(WorldObjectsTest, RobotDrivingAlongXPushesTheDoorOpen) {
  wbcd::sim::ClosedLoopSetup setup = DriveSetup(0.5, 0.5);
  // Hinge 0.5 m to the left, panel to y = 0.1 m: it meets the left wheels and the base box.
  setup.backend.world.door = DoorParams{.hinge_xy = Eigen::Vector2d(1.0, 0.5),
                                        .panel_length_m = 0.4,
                                        .panel_height_m = 0.8,
                                        .mass_kg = 3.0,
                                        .stiffness_nm_per_rad = 2.0,
                                        .damping_nms_per_rad = 1.0,
                                        .friction = 0.3};
  wbcd::sim::ClosedLoop loop(Robot().model, setup);
  wbcd::sim::TickRecord rec;
  double angle_max = 0.0, angle_min = 0.0, tilt_max = 0.0;
  for (int k = 0; k < 4000; ++k) {
    ASSERT_TRUE(loop.Step(&rec)) << "t = " << rec.t_s;
    angle_max = std::max(angle_max, loop.backend().world().door_angle_rad());
    angle_min = std::min(angle_min, loop.backend().world().door_angle_rad());
    tilt_max = std::max(tilt_max, rec.tilt_rad);
  }
  std::printf(
      "door pushed by the robot: angle max %.3f rad, min %.4f rad, tilt max %.4f rad, "
      "base x %.3f m\n",
      angle_max, angle_min, tilt_max, rec.p_WG.x());
  EXPECT_GT(angle_max, 0.8);
  EXPECT_GT(angle_min, -0.01);
  EXPECT_LT(tilt_max, 0.2);
  EXPECT_GT(rec.p_WG.x(), 1.5);  // it got past
}

// Bodies and velocity indices of the arm (arm_1 .. arm_6).
std::array<int, 6> ArmVelocityIndices(const wbc::Model& model) {
  std::array<int, 6> v{};
  for (int j = 0; j < 6; ++j) {
    const int body = model.FindJoint("arm_" + std::to_string(j + 1));
    v[static_cast<std::size_t>(j)] = model.bodies()[static_cast<std::size_t>(body)].v_index;
  }
  return v;
}

// The end-effector sphere never touches the robot's own colliders: with the arm folded into
// the base box it reports nothing, while lowered into the ground it reports the ground.
TEST(WorldObjectsTest, EndEffectorIgnoresTheRobotAndTouchesTheGround) {
  const wbc::Model& model = Robot().model;
  SimWorld world(model, SimWorldParams{});
  const int ee = model.FindFrame("arm_ee");
  wbc::Workspace ws(model);
  const std::array<int, 6> arm_v = ArmVelocityIndices(model);
  Eigen::VectorXd q = wbcd::test::NominalStandingQ(Robot(), 0.5);
  bool found = false;
  // Search a folded arm whose sphere centre lies inside the 0.8 x 0.36 x
  // 0.18 m base box, shrunk by the radius.
  for (double a2 = -2.0; a2 < 2.0 && !found; a2 += 0.05) {
    for (double a3 = -2.6; a3 < 2.6 && !found; a3 += 0.05) {
      q(arm_v[1] + 1) = a2;
      q(arm_v[2] + 1) = a3;
      wbc::ForwardKinematics(model, q, &ws);
      const Eigen::Vector3d p_BE =
          wbc::BasePose(q).inverse() * wbc::FramePose(model, ws, ee).translation();
      found = std::abs(p_BE.x()) < 0.4 - 0.04 && std::abs(p_BE.y()) < 0.18 - 0.04 &&
              std::abs(p_BE.z()) < 0.09 - 0.04;
    }
  }
  ASSERT_TRUE(found) << "no folded posture puts the sphere in the base box";
  world.SetState(q, Eigen::VectorXd::Zero(model.nv()));
  EXPECT_FALSE(world.ee_contact().in_contact);
  for (int k = 0; k < 10; ++k) world.Step();
  EXPECT_FALSE(world.ee_contact().in_contact);
  EXPECT_EQ(world.ee_contact().object, ContactObject::kNone);

  // The nominal arm over the trunk, the whole robot lowered until the sphere dips 5 mm into the
  // ground (a detection check: SetState runs collision detection).
  q = wbcd::test::NominalStandingQ(Robot(), 0.0);
  wbc::ForwardKinematics(model, q, &ws);
  q(2) -= wbc::FramePose(model, ws, ee).translation().z() - 0.035;
  world.SetState(q, Eigen::VectorXd::Zero(model.nv()));
  EXPECT_TRUE(world.ee_contact().in_contact);
  EXPECT_EQ(world.ee_contact().object, ContactObject::kGround);
}

// The robot stands (joint PD) with its arm turned to the left and pulled by a joint PD towards
// a posture 3 cm behind the wall's face. At rest the contact force on the end effector must be
// the force that the arm's torques push with, from the statics of the arm:
//   G_arm(q) = tau_arm + J_arm(q)' f,  f the force on the robot at the contact point.
TEST(WorldObjectsTest, EndEffectorPressedOnTheWallFeelsTheArmsPush) {
  const wbcd::LoadedRobot& robot = Robot();
  const wbc::Model& model = robot.model;
  const std::array<int, 6> arm_v = ArmVelocityIndices(model);
  const int ee = model.FindFrame("arm_ee");
  wbc::Workspace ws(model);
  Eigen::VectorXd q_nom = robot.config.robot.nominal_posture;
  const Eigen::Vector<double, 6> arm_target(M_PI / 2, 0.3, 0.6, 0.0, 0.4, 0.0);
  for (int j = 0; j < 6; ++j) q_nom(arm_v[static_cast<std::size_t>(j)] - 6) = arm_target(j);
  Eigen::VectorXd q0 = wbcd::test::NominalStandingQ(robot, 0.0);
  q0.tail(model.num_joints()) = q_nom;
  wbc::ForwardKinematics(model, q0, &ws);
  const Eigen::Vector3d p_WE0 = wbc::FramePose(model, ws, ee).translation();
  ASSERT_GT(p_WE0.y(), 0.4) << "the arm should reach to the left";
  // The PD also pulls the sphere along -x (arm_1 turned 0.1 rad further): friction holds it.
  q_nom(arm_v[0] - 6) += 0.1;

  wbcd::sim::SimBackendParams p;
  p.initial_q = q0;
  p.initial_q(arm_v[1] + 1) -= 0.15;  // start clear of the wall
  p.world.ee_friction = 0.8;          // x 0.5 of the wall: mu = 0.4
  const double radius = p.world.ee_radius_m;
  p.world.wall = WallParams{.x_start_m = p_WE0.x() - 0.5,
                            .x_end_m = p_WE0.x() + 0.5,
                            .face_y_m = p_WE0.y() + radius - 0.03,
                            .height_m = 1.5,
                            .friction = 0.5};
  wbcd::sim::SimBackend backend(model, p);
  backend.Configure();
  backend.Activate();
  hal::State s = backend.MakeState();
  hal::Command cmd = backend.MakeCommand();
  Eigen::Vector3d f_sum = Eigen::Vector3d::Zero(), f_statics_sum = Eigen::Vector3d::Zero();
  double normal_sum = 0.0;
  int n = 0;
  bool always_wall = true;
  std::int64_t wall_allocs = 0;  // in Write while the sphere rests on the wall
  Eigen::VectorXd q(model.nq()), v(model.nv());
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, model.nv());
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(backend.Read(0, &s), hal::IoStatus::kOk);
    cmd.joint_torque = 2000.0 * (q_nom - s.joint_position) - 60.0 * s.joint_velocity;
    cmd.joint_torque.segment<4>(12) = -5.0 * s.joint_velocity.segment<4>(12);
    // The arm: gravity compensation plus a softer PD, so the push is the PD's.
    wbcd::estimation::StateFromSensors(s, &q, &v);
    const Eigen::VectorXd& g_now = wbc::Gravity(model, q, &ws);
    for (int j = 0; j < 6; ++j) {
      const std::size_t vi = static_cast<std::size_t>(arm_v[static_cast<std::size_t>(j)]);
      const int i = static_cast<int>(vi) - 6;
      const double kp = j < 3 ? 500.0 : 50.0;
      cmd.joint_torque(i) = g_now(static_cast<Eigen::Index>(vi)) +
                            kp * (q_nom(i) - s.joint_position(i)) - 5.0 * s.joint_velocity(i);
    }
    {
      wbcd::test::NoAllocGuard guard;
      ASSERT_EQ(backend.Write(0, cmd), hal::IoStatus::kOk);
      if (k >= 2000) wall_allocs += guard.count();
    }
    if (k < 2000) continue;
    const wbcd::sim::EndEffectorContact& c = backend.world().ee_contact();
    ASSERT_TRUE(c.in_contact) << "t = " << backend.world().time_s();
    always_wall = always_wall && c.object == ContactObject::kWall;
    // Statics at the state after the step, with the torque that was applied during it.
    backend.world().GetState(&q, &v);
    const Eigen::VectorXd& g = wbc::Gravity(model, q, &ws);
    const Eigen::Vector3d p_WC =
        wbc::FramePose(model, ws, ee).translation() - radius * p.world.wall->FaceNormal();
    const int body = model.frames()[static_cast<std::size_t>(ee)].body;
    const wbc::RigidTransform& X_WB = ws.X_WB[static_cast<std::size_t>(body)];
    wbc::PointJacobian(model, ws, body, X_WB.inverse() * p_WC, J);
    Eigen::Matrix<double, 6, 3> Jt;
    Eigen::Vector<double, 6> rhs;
    for (int j = 0; j < 6; ++j) {
      const int vi = arm_v[static_cast<std::size_t>(j)];
      Jt.row(j) = J.col(vi).transpose();
      rhs(j) = g(vi) - backend.applied_torque()(vi - 6);
    }
    const Eigen::Vector3d f_robot = Jt.colPivHouseholderQr().solve(rhs);
    f_statics_sum += f_robot;
    f_sum += c.force_W;
    normal_sum += c.normal_force_n;
    ++n;
  }
  const Eigen::Vector3d f = f_sum / n, f_statics = f_statics_sum / n;
  std::printf(
      "ee on the wall: contact force %.2f %.2f %.2f N (normal %.2f N), statics of the arm "
      "%.2f %.2f %.2f N\n",
      f.x(), f.y(), f.z(), normal_sum / n, f_statics.x(), f_statics.y(), f_statics.z());
  EXPECT_TRUE(always_wall);
  if (wbcd::test::NoAllocGuard::Available()) {
    EXPECT_EQ(wall_allocs, 0);
  }
  // A real push, against the face normal (the wall pushes the sphere back), and friction along
  // +x against the pull.
  EXPECT_GT(normal_sum / n, 8.0);
  EXPECT_GT(f.x(), 0.5);
  EXPECT_NEAR(normal_sum / n, f.dot(p.world.wall->FaceNormal()), 1e-6 + 1e-9 * normal_sum / n);
  EXPECT_LT((f - f_statics).norm(), 0.05 * f_statics.norm() + 0.5);
}

// Bullet allocates while its arrays grow to the largest contact set seen (sim_backend_test: the
// first few hundred ticks of standing). With bumps, each chord box a wheel reaches is a new
// broadphase pair and manifold: count Write's allocations over a first bump and over a second,
// identical one. Read never allocates.
TEST(WorldObjectsTest, AllocationsOverBumpsSettleAfterTheFirst) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations cannot be counted";
  const wbc::Model& model = Robot().model;
  wbcd::sim::SimBackendParams p;
  p.initial_q = wbcd::test::NominalStandingQ(Robot(), 0.0);
  p.world.bumps = {BumpParams{.x_center_m = 1.0, .height_m = 0.03, .length_m = 0.6},
                   BumpParams{.x_center_m = 2.5, .height_m = 0.03, .length_m = 0.6}};
  wbcd::sim::SimBackend backend(model, p);
  backend.Configure();
  backend.Activate();
  hal::State s = backend.MakeState();
  hal::Command cmd = backend.MakeCommand();
  const Eigen::VectorXd q_nom = Robot().config.robot.nominal_posture;
  Eigen::VectorXd q(model.nq()), v(model.nv());
  std::int64_t read_allocs = 0, flat = 0, first = 0, second = 0;
  int ticks = 0;
  double x = 0.0;
  // Joint PD on the legs and the arm, wheels at 1 m/s: x of the base from 0 to past 3.1 m
  // (hind wheels off the second bump at 2.5 + 0.3 + 0.1 + 0.37 m).
  while (x < 3.3 && ticks < 6000) {
    {
      wbcd::test::NoAllocGuard guard;
      ASSERT_EQ(backend.Read(0, &s), hal::IoStatus::kOk);
      read_allocs += guard.count();
    }
    cmd.joint_torque.noalias() = 2000.0 * (q_nom - s.joint_position);
    cmd.joint_torque.noalias() -= 60.0 * s.joint_velocity;
    for (int w = 12; w < 16; ++w) cmd.joint_torque(w) = 20.0 * (10.0 - s.joint_velocity(w));
    wbcd::test::NoAllocGuard guard;
    ASSERT_EQ(backend.Write(0, cmd), hal::IoStatus::kOk);
    x = s.base_position_W.x();
    (x < 0.3 ? flat : x < 1.9 ? first : second) += guard.count();
    ++ticks;
  }
  backend.world().GetState(&q, &v);
  std::printf(
      "allocations: Read %lld; Write on flat ground (to x = 0.3 m) %lld, over the first "
      "bump (to 1.9 m) %lld, over the second (to %.2f m, %d ticks) %lld\n",
      static_cast<long long>(read_allocs), static_cast<long long>(flat),
      static_cast<long long>(first), q(0), ticks, static_cast<long long>(second));
  EXPECT_GT(q(0), 3.1) << "the robot should have crossed both bumps";
  EXPECT_EQ(read_allocs, 0);
  EXPECT_EQ(second, 0);
}

}  // namespace
