// The closed loop in Bullet: wbc::Controller (config/wbcd.yaml) drives SimBackend in lockstep,
// ideal sensors, 1 kHz. Standing still for 2 s, then a 3 s straight drive with a CoM reference
// ramped to 0.5 m/s. Prints the real-time factor of physics + controller.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "sim_backend/sim_backend.h"
#include "test/sim/sim_test_util.h"
#include "wbc/controller/controller.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/kinematics.h"

namespace {

constexpr double kDt = 0.001;

struct LoopResult {
  int failures = 0;          // ticks whose status was not kOk
  int contact_lost = 0;      // ticks with a wheel off the ground
  double com_err_max = 0.0;  // max |p_WG - p_WG*| [m]
  double com_x_err_max = 0.0;
  double com_z_err_max = 0.0;
  double tilt_max = 0.0;    // [rad]
  double tilt_max_t = 0.0;  // when [s]
  double wall_s = 0.0;      // host time of the loop [s]
  double sim_s = 0.0;
  std::int64_t clamps = 0;
  Eigen::Vector3d final_com = Eigen::Vector3d::Zero();
};

// Speed profile of the drive: 0 to v_max in t_ramp (constant acceleration), then constant.
struct Drive {
  double v_max = 0.0;
  double t_ramp = 1.0;
  double a(double t) const { return t < t_ramp ? v_max / t_ramp : 0.0; }
  double v(double t) const { return t < t_ramp ? v_max * t / t_ramp : v_max; }
  double x(double t) const {
    return t < t_ramp ? 0.5 * v_max / t_ramp * t * t : 0.5 * v_max * t_ramp + v_max * (t - t_ramp);
  }
};

LoopResult RunClosedLoop(double seconds, const Drive& drive) {
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(wbcd::test::kSimConfig);
  const wbc::Model& model = robot.model;
  wbc::ControllerSetup setup;
  setup.config = robot.config.controller;
  setup.wheel_radius_m = robot.config.robot.wheel_radius_m;
  setup.end_effector_frame = robot.config.robot.end_effector_frame;
  wbc::Controller controller(model, setup);

  wbcd::sim::SimBackendParams params;
  params.initial_q = wbcd::test::NominalStandingQ(robot);
  params.world.wheel_radius_m = robot.config.robot.wheel_radius_m;
  wbcd::sim::SimBackend backend(model, params);
  backend.Configure();
  backend.Activate();

  // References: the initial quadruped CoM, the nominal posture, the initial end-effector pose,
  // the initial wheel angles, all moved forward by the drive's x(t).
  wbc::Workspace ws(model);
  const Eigen::VectorXd& q0 = params.initial_q;
  const Eigen::Vector3d p_WG0 =
      wbc::ComputeCenterOfMass(model, q0, wbc::BodySubset::kQuadruped, &ws);
  wbc::ForwardKinematics(model, q0, &ws);
  const wbc::Frame& ee = model.frames()[static_cast<std::size_t>(
      model.FindFrame(robot.config.robot.end_effector_frame))];
  const wbc::RigidTransform X_WE0 = ws.X_WB[static_cast<std::size_t>(ee.body)] * ee.X_BF;
  const Eigen::Vector4d q_wheel0 = q0.segment<4>(7 + 12);
  const double r = robot.config.robot.wheel_radius_m;

  wbc::ControllerState state = controller.MakeState();
  wbc::ControllerReference ref = controller.MakeReference();
  wbc::ControllerOutput out = controller.MakeOutput();
  ref.posture = robot.config.robot.nominal_posture;
  ref.R_WE = Eigen::Quaterniond(X_WE0.rotation());
  hal::State sensors = backend.MakeState();
  hal::Command cmd = backend.MakeCommand();

  LoopResult res;
  const int steps = static_cast<int>(std::lround(seconds / kDt));
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    if (backend.Read(0, &sensors) != hal::IoStatus::kOk) {
      ADD_FAILURE() << "backend read failed at t = " << t;
      break;
    }
    wbcd::test::StateFromSensors(sensors, &state.q, &state.v);
    state.wheel_in_contact = sensors.wheel_contact;
    for (bool c : sensors.wheel_contact) {
      if (!c) {
        ++res.contact_lost;
        break;
      }
    }
    const Eigen::Vector3d dx(drive.x(t), 0.0, 0.0), dv(drive.v(t), 0.0, 0.0),
        da(drive.a(t), 0.0, 0.0);
    ref.p_WG = p_WG0 + dx;
    ref.v_WG = dv;
    ref.a_WG = da;
    ref.p_WE = X_WE0.translation() + dx;
    ref.v_WE = dv;
    ref.a_WE = da;
    ref.q_wheel = q_wheel0 + Eigen::Vector4d::Constant(drive.x(t) / r);
    ref.qd_wheel.setConstant(drive.v(t) / r);
    ref.qdd_wheel.setConstant(drive.a(t) / r);
    if (controller.Update(state, ref, &out) != wbc::ControllerStatus::kOk) ++res.failures;
    cmd.joint_torque = out.tau;
    if (backend.Write(0, cmd) != hal::IoStatus::kOk) {
      ADD_FAILURE() << "backend write failed at t = " << t;
      break;
    }
    // Errors against the true CoM (the controller's own state is the same here: ideal sensors).
    const Eigen::Vector3d err =
        wbc::ComputeCenterOfMass(model, state.q, wbc::BodySubset::kQuadruped, &ws) - ref.p_WG;
    res.com_err_max = std::max(res.com_err_max, err.norm());
    res.com_x_err_max = std::max(res.com_x_err_max, std::abs(err.x()));
    res.com_z_err_max = std::max(res.com_z_err_max, std::abs(err.z()));
    const double tilt = wbcd::test::BaseTilt(sensors.imu_orientation_WB);
    if (tilt > res.tilt_max) {
      res.tilt_max = tilt;
      res.tilt_max_t = t;
    }
    if (!std::isfinite(err.norm())) {
      ADD_FAILURE() << "non-finite state at t = " << t;
      break;
    }
  }
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  res.sim_s = backend.world().time_s();
  res.clamps = backend.torque_limit_clamps();
  res.final_com = wbc::ComputeCenterOfMass(model, state.q, wbc::BodySubset::kQuadruped, &ws);
  std::printf(
      "closed loop %.1f s (v_max %.2f m/s): failures %d, contact lost %d ticks, CoM err max %.5f m "
      "(x %.5f, z %.5f), "
      "tilt max %.4f rad at t = %.3f s, torque clamps %lld, wall %.3f s, real-time factor %.2f\n",
      res.sim_s, drive.v_max, res.failures, res.contact_lost, res.com_err_max, res.com_x_err_max,
      res.com_z_err_max, res.tilt_max, res.tilt_max_t, static_cast<long long>(res.clamps),
      res.wall_s, res.sim_s / res.wall_s);
  return res;
}

TEST(SimClosedLoopTest, StandsStillFor2Seconds) {
  const LoopResult res = RunClosedLoop(2.0, Drive{});
  EXPECT_DOUBLE_EQ(res.sim_s, 2.0);
  EXPECT_EQ(res.failures, 0);
  EXPECT_EQ(res.contact_lost, 0);
  // Brief: CoM height error < 1 cm, base tilt < 0.05 rad (the paper's base pitch stays within
  // 0.09 rad while crossing bumps; standing on flat ground must do far better).
  EXPECT_LT(res.com_z_err_max, 0.01);
  EXPECT_LT(res.com_err_max, 0.01);
  EXPECT_LT(res.tilt_max, 0.05);
  EXPECT_EQ(res.clamps, 0);
}

TEST(SimClosedLoopTest, DrivesStraightAtHalfAMetrePerSecond) {
  const LoopResult res = RunClosedLoop(3.0, Drive{0.5, 1.0});
  EXPECT_EQ(res.failures, 0);
  EXPECT_EQ(res.contact_lost, 0);
  // Issue 6's door target is a CoM x RMS of 1 cm at 1 m/s; at half the speed the maximum error
  // over the ramp (0.5 m/s^2) and the cruise must stay within 2 cm.
  EXPECT_LT(res.com_x_err_max, 0.02);
  EXPECT_LT(res.com_z_err_max, 0.01);
  EXPECT_LT(res.tilt_max, 0.05);
  // It went where it was sent: x(3 s) = 0.25 + 1.0 = 1.25 m.
  EXPECT_GT(res.final_com.x(), 1.2);
}

}  // namespace
