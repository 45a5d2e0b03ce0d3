// The daemon's estimator predicts the state forward by the known measurement latency
// (estimation/state_prediction.h; docs/controller.md, "Margins"): exact for a constant twist and
// constant joint rates, bit for bit the measurement without a latency, checks on the measurement.

#include "daemon/estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "daemon/config/config.h"
#include "estimation/state_from_sensors.h"
#include "estimation/state_prediction.h"
#include "test/support/no_alloc_guard.h"

namespace {

const std::string kConfig = std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml";

struct Fixture {
  wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(kConfig);
  hal::State sensors;
  wbc::ControllerState state;

  Fixture() {
    const int na = robot.model.num_joints();
    sensors.joint_position = robot.config.robot.nominal_posture;
    sensors.joint_velocity = Eigen::VectorXd::Zero(na);
    sensors.joint_torque = Eigen::VectorXd::Zero(na);
    sensors.joint_velocity(0) = 0.3;
    sensors.joint_velocity(12) = 5.0;  // a wheel
    sensors.base_position_W = Eigen::Vector3d(1.0, 2.0, 0.5);
    sensors.imu_orientation_WB =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
    sensors.imu_angular_velocity_B = Eigen::Vector3d(0.1, -0.2, 0.8);
    sensors.base_velocity_W = Eigen::Vector3d(0.9, 0.3, -0.05);
    state.q = robot.model.NeutralConfiguration();
    state.v = Eigen::VectorXd::Zero(robot.model.nv());
  }
};

TEST(Estimator, PredictsTheStateForwardByTheKnownLatency) {
  Fixture f;
  const double T = 0.004;
  const wbcd::Estimator none(f.robot.model, f.robot.config.safety.estimator);
  const wbcd::Estimator predicting(f.robot.model, f.robot.config.safety.estimator, T);
  wbc::ControllerState measured = f.state, predicted = f.state;
  ASSERT_EQ(none.Update(f.sensors, &measured), wbcd::Reason::kNone);
  ASSERT_EQ(predicting.Update(f.sensors, &predicted), wbcd::Reason::kNone);
  // Without a latency: the measurement itself.
  Eigen::VectorXd q0 = f.state.q, v0 = f.state.v;
  wbcd::estimation::StateFromSensors(f.sensors, &q0, &v0);
  EXPECT_EQ(measured.q, q0);
  // With one: the base moved by v_W T, turned by Exp(w_B T), the joints by qd T; v as measured.
  EXPECT_EQ(predicted.v, measured.v);
  const Eigen::Vector3d p = f.sensors.base_position_W + f.sensors.base_velocity_W * T;
  EXPECT_LT((predicted.q.head<3>() - p).norm(), 1e-12);
  const Eigen::Vector3d w = f.sensors.imu_angular_velocity_B;
  const Eigen::Quaterniond R = f.sensors.imu_orientation_WB *
                               Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * T, w.normalized()));
  const Eigen::Quaterniond R_seen(predicted.q(6), predicted.q(3), predicted.q(4), predicted.q(5));
  EXPECT_LT(R_seen.angularDistance(R), 1e-12);
  EXPECT_NEAR(predicted.q(7 + 0), measured.q(7 + 0) + 0.3 * T, 1e-15);
  EXPECT_NEAR(predicted.q(7 + 12), measured.q(7 + 12) + 5.0 * T, 1e-15);
  EXPECT_EQ(predicted.q.segment(8, 11), measured.q.segment(8, 11));  // joints at rest
}

TEST(Estimator, PredictionAllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  Fixture f;
  const wbcd::Estimator predicting(f.robot.model, f.robot.config.safety.estimator, 0.003);
  predicting.Update(f.sensors, &f.state);
  wbcd::test::NoAllocGuard guard;
  wbcd::test::SetEigenMallocAllowed(false);
  for (int i = 0; i < 10; ++i) predicting.Update(f.sensors, &f.state);
  wbcd::estimation::PredictState(0.002, f.state.v, &f.state.q);
  wbcd::test::SetEigenMallocAllowed(true);
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
