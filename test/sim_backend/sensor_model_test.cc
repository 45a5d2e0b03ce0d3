// SimBackend's sensor model: the default is exact, biases show up exactly, latencies delay by
// exactly N control periods, the noise has the configured std, runs are reproducible from the
// seed, bad parameters are refused by name, and Read allocates nothing.

#include "sim_backend/sensor_model.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <deque>
#include <functional>
#include <string>

#include "sim_backend/sim_backend.h"
#include "test/sim_backend/sim_test_util.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/errors.h"

namespace {

using wbcd::sim::SensorModelParams;
using wbcd::sim::SimBackend;
using wbcd::sim::SimBackendParams;

const wbcd::LoadedRobot& Robot() {
  static const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(wbcd::test::kSimConfig);
  return robot;
}

// The exact sensor values of the backend's world (what SimBackend measures before its model).
hal::State Truth(const SimBackend& backend) {
  const wbc::Model& model = Robot().model;
  Eigen::VectorXd q, v;
  backend.world().GetState(&q, &v);
  hal::State t = backend.MakeState();
  const int na = model.num_joints();
  t.joint_position = q.tail(na);
  t.joint_velocity = v.tail(na);
  t.joint_torque = backend.applied_torque();
  t.imu_orientation_WB = Eigen::Quaterniond(q(6), q(3), q(4), q(5));
  t.imu_angular_velocity_B = v.head<3>();
  t.base_position_W = q.head<3>();
  t.base_velocity_W = t.imu_orientation_WB * Eigen::Vector3d(v.segment<3>(3));
  return t;
}

// A backend standing on a joint PD that reads the true state (so that sensor errors do not feed
// back into the motion, and every variant of a test sees the same motion).
class Stand {
 public:
  explicit Stand(const SensorModelParams& sensors) : backend_(Robot().model, Params(sensors)) {
    backend_.Configure();
    backend_.Activate();
    cmd_ = backend_.MakeCommand();
  }
  static SimBackendParams Params(const SensorModelParams& sensors) {
    SimBackendParams p;
    p.initial_q = wbcd::test::NominalStandingQ(Robot(), 0.01);
    p.sensors = sensors;
    return p;
  }
  void Step() {
    backend_.world().GetState(&q_, &v_);
    const int na = Robot().model.num_joints();
    cmd_.joint_torque =
        2000.0 * (Robot().config.robot.nominal_posture - q_.tail(na)) - 60.0 * v_.tail(na);
    cmd_.joint_torque.segment<4>(12) = -5.0 * v_.tail(na).segment<4>(12);
    ASSERT_EQ(backend_.Write(0, cmd_), hal::IoStatus::kOk);
  }
  SimBackend& backend() { return backend_; }

 private:
  SimBackend backend_;
  hal::Command cmd_;
  Eigen::VectorXd q_, v_;
};

// Rotation vector of R_a^-1 R_b [rad].
Eigen::Vector3d RotationBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::AngleAxisd aa(a.conjugate() * b);
  return aa.angle() * aa.axis();
}

TEST(SensorModelTest, DefaultIsTheExactState) {
  Stand stand(SensorModelParams{});
  hal::State s = stand.backend().MakeState();
  for (int k = 0; k < 50; ++k) {
    stand.Step();
    ASSERT_EQ(stand.backend().Read(0, &s), hal::IoStatus::kOk);
    const hal::State t = Truth(stand.backend());
    // Bit-identical: the ideal groups are copied, never offset by a zero.
    EXPECT_EQ(s.joint_position, t.joint_position);
    EXPECT_EQ(s.joint_velocity, t.joint_velocity);
    EXPECT_EQ(s.joint_torque, t.joint_torque);
    EXPECT_EQ(s.imu_orientation_WB.coeffs(), t.imu_orientation_WB.coeffs());
    EXPECT_EQ(s.imu_angular_velocity_B, t.imu_angular_velocity_B);
    EXPECT_EQ(s.base_position_W, t.base_position_W);
    EXPECT_EQ(s.base_velocity_W, t.base_velocity_W);
  }
}

TEST(SensorModelTest, BiasShowsUpExactly) {
  const int na = Robot().model.num_joints();
  SensorModelParams p;
  p.joint_position.bias = Eigen::VectorXd::LinSpaced(na, -0.01, 0.02);  // per joint [rad]
  p.joint_velocity.bias = Eigen::VectorXd::Constant(1, 0.1);            // all joints [rad/s]
  p.joint_torque.bias = Eigen::VectorXd::Constant(1, -2.0);             // [N m]
  p.imu_orientation.bias = Eigen::Vector3d(0.01, -0.02, 0.03);          // [rad]
  p.imu_angular_velocity.bias = Eigen::Vector3d(0.001, 0.002, -0.003);  // [rad/s]
  p.gps_position.bias = Eigen::Vector3d(0.5, -0.2, 0.1);                // [m]
  p.gps_velocity.bias = Eigen::Vector3d(-0.05, 0.0, 0.02);              // [m/s]
  Stand stand(p);
  hal::State s = stand.backend().MakeState();
  for (int k = 0; k < 20; ++k) {
    stand.Step();
    ASSERT_EQ(stand.backend().Read(0, &s), hal::IoStatus::kOk);
    const hal::State t = Truth(stand.backend());
    EXPECT_LT((s.joint_position - t.joint_position - p.joint_position.bias).norm(), 1e-12);
    EXPECT_LT((s.joint_velocity - t.joint_velocity - Eigen::VectorXd::Constant(na, 0.1)).norm(),
              1e-12);
    EXPECT_LT((s.joint_torque - t.joint_torque - Eigen::VectorXd::Constant(na, -2.0)).norm(),
              1e-12);
    EXPECT_LT((RotationBetween(t.imu_orientation_WB, s.imu_orientation_WB) -
               Eigen::Vector3d(p.imu_orientation.bias))
                  .norm(),
              1e-12);
    EXPECT_LT((s.imu_angular_velocity_B - t.imu_angular_velocity_B -
               Eigen::Vector3d(p.imu_angular_velocity.bias))
                  .norm(),
              1e-12);
    EXPECT_LT((s.base_position_W - t.base_position_W - Eigen::Vector3d(p.gps_position.bias)).norm(),
              1e-12);
    EXPECT_LT((s.base_velocity_W - t.base_velocity_W - Eigen::Vector3d(p.gps_velocity.bias)).norm(),
              1e-12);
  }
}

TEST(SensorModelTest, LatencyDelaysByExactlyNPeriods) {
  SensorModelParams p;
  p.joint_position.latency_periods = 3;
  p.joint_velocity.latency_periods = 1;
  p.joint_torque.latency_periods = 2;
  p.imu_orientation.latency_periods = 4;
  p.imu_angular_velocity.latency_periods = 5;
  p.gps_position.latency_periods = 10;
  p.gps_velocity.latency_periods = 7;
  Stand stand(p);
  std::deque<hal::State> history = {Truth(stand.backend())};  // history[k]: truth after k steps
  hal::State s = stand.backend().MakeState();
  const auto past = [&](int n) -> const hal::State& {
    const int k = static_cast<int>(history.size()) - 1 - n;
    return history[static_cast<std::size_t>(std::max(0, k))];  // before n periods: the first
  };
  for (int k = 0; k < 60; ++k) {
    ASSERT_EQ(stand.backend().Read(0, &s), hal::IoStatus::kOk);
    EXPECT_EQ(s.joint_position, past(3).joint_position) << k;
    EXPECT_EQ(s.joint_velocity, past(1).joint_velocity) << k;
    EXPECT_EQ(s.joint_torque, past(2).joint_torque) << k;
    EXPECT_EQ(s.imu_orientation_WB.coeffs(), past(4).imu_orientation_WB.coeffs()) << k;
    EXPECT_EQ(s.imu_angular_velocity_B, past(5).imu_angular_velocity_B) << k;
    EXPECT_EQ(s.base_position_W, past(10).base_position_W) << k;
    EXPECT_EQ(s.base_velocity_W, past(7).base_velocity_W) << k;
    // And not the current truth (the robot moves while it settles on the wheels).
    if (k > 3) {
      EXPECT_NE(s.joint_velocity, history.back().joint_velocity) << k;
    }
    stand.Step();
    history.push_back(Truth(stand.backend()));
  }
}

TEST(SensorModelTest, NoiseHasTheConfiguredStd) {
  SensorModelParams p;
  const double sigma[7] = {1e-3, 0.02, 0.5, 0.005, 0.01, 0.05, 0.03};
  p.joint_position.noise_std = sigma[0];
  p.joint_velocity.noise_std = sigma[1];
  p.joint_torque.noise_std = sigma[2];
  p.imu_orientation.noise_std = sigma[3];
  p.imu_angular_velocity.noise_std = sigma[4];
  p.gps_position.noise_std = sigma[5];
  p.gps_velocity.noise_std = sigma[6];
  Stand stand(p);
  hal::State s = stand.backend().MakeState();
  double sum[7] = {}, sum2[7] = {};
  int count[7] = {};
  const auto add = [&](int g, const Eigen::Ref<const Eigen::VectorXd>& e) {
    sum[g] += e.sum();
    sum2[g] += e.squaredNorm();
    count[g] += static_cast<int>(e.size());
  };
  const int ticks = 2000;
  for (int k = 0; k < ticks; ++k) {
    stand.Step();
    ASSERT_EQ(stand.backend().Read(0, &s), hal::IoStatus::kOk);
    const hal::State t = Truth(stand.backend());
    add(0, s.joint_position - t.joint_position);
    add(1, s.joint_velocity - t.joint_velocity);
    add(2, s.joint_torque - t.joint_torque);
    add(3, RotationBetween(t.imu_orientation_WB, s.imu_orientation_WB));
    add(4, s.imu_angular_velocity_B - t.imu_angular_velocity_B);
    add(5, s.base_position_W - t.base_position_W);
    add(6, s.base_velocity_W - t.base_velocity_W);
  }
  for (int g = 0; g < 7; ++g) {
    const double mean = sum[g] / count[g];
    const double std = std::sqrt(sum2[g] / count[g] - mean * mean);
    std::printf("group %d: %d samples, mean %.3g, std %.4g (configured %.4g)\n", g, count[g], mean,
                std, sigma[g]);
    EXPECT_NEAR(std, sigma[g], 0.1 * sigma[g]) << "group " << g;
    EXPECT_LT(std::abs(mean), 5.0 * sigma[g] / std::sqrt(count[g])) << "group " << g;
  }
}

TEST(SensorModelTest, TheSeedMakesRunsReproducible) {
  SensorModelParams p;
  p.joint_position.noise_std = 1e-3;
  p.gps_velocity.noise_std = 0.01;
  SensorModelParams other = p;
  other.seed = p.seed + 1;
  Stand a(p), b(p), c(other);
  hal::State sa = a.backend().MakeState(), sb = sa, sc = sa;
  for (int k = 0; k < 20; ++k) {
    a.Step();
    b.Step();
    c.Step();
    a.backend().Read(0, &sa);
    b.backend().Read(0, &sb);
    c.backend().Read(0, &sc);
    EXPECT_EQ(sa.joint_position, sb.joint_position);
    EXPECT_EQ(sa.base_velocity_W, sb.base_velocity_W);
    EXPECT_NE(sa.joint_position, sc.joint_position);
    // Reading twice in one period gives the same sample.
    hal::State again = sa;
    a.backend().Read(0, &again);
    EXPECT_EQ(again.joint_position, sa.joint_position);
  }
}

TEST(SensorModelTest, BadParametersAreRefusedByName) {
  const auto expect_error = [](const std::function<void(SensorModelParams*)>& edit,
                               const std::string& name) {
    SensorModelParams p;
    edit(&p);
    SimBackend backend(Robot().model, Stand::Params(p));
    try {
      backend.Configure();
      ADD_FAILURE() << "no error for " << name;
    } catch (const wbc::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    EXPECT_EQ(backend.lifecycle_state(), hal::LifecycleState::kUnconfigured);
  };
  expect_error([](auto* p) { p->joint_velocity.noise_std = -1.0; },
               "sensors.joint_velocity.noise_std");
  expect_error([](auto* p) { p->joint_torque.noise_std = std::nan(""); },
               "sensors.joint_torque.noise_std");
  expect_error([](auto* p) { p->imu_orientation.bias = Eigen::Vector2d(0.1, 0.1); },
               "sensors.imu_orientation.bias");
  expect_error([](auto* p) { p->joint_position.bias = Eigen::Vector3d(0.1, 0.1, 0.1); },
               "sensors.joint_position.bias");
  expect_error([](auto* p) { p->gps_velocity.bias = Eigen::VectorXd::Constant(1, INFINITY); },
               "sensors.gps_velocity.bias");
  expect_error([](auto* p) { p->gps_position.latency_periods = -1; },
               "sensors.gps_position.latency_periods");
}

// Read (sensor model output) never allocates; Write (Bullet's step, then the sensor model's
// sample) allocates only while Bullet warms up.
TEST(SensorModelTest, ReadAndWriteDoNotAllocateWithNoiseAndLatency) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations cannot be counted";
  SensorModelParams p;
  for (wbcd::sim::SensorErrorParams* g :
       {&p.joint_position, &p.joint_velocity, &p.joint_torque, &p.imu_orientation,
        &p.imu_angular_velocity, &p.gps_position, &p.gps_velocity}) {
    g->noise_std = 1e-3;
    g->bias = Eigen::VectorXd::Constant(1, 1e-3);
    g->latency_periods = 5;
  }
  Stand stand(p);
  hal::State s = stand.backend().MakeState();
  for (int k = 0; k < 500; ++k) stand.Step();  // Bullet's warm-up (sim_backend_test)
  std::int64_t read_allocs = 0, write_allocs = 0;
  for (int k = 0; k < 1000; ++k) {
    {
      wbcd::test::SetEigenMallocAllowed(false);
      wbcd::test::NoAllocGuard guard;
      ASSERT_EQ(stand.backend().Read(0, &s), hal::IoStatus::kOk);
      read_allocs += guard.count();
      wbcd::test::SetEigenMallocAllowed(true);
    }
    wbcd::test::NoAllocGuard guard;
    stand.Step();
    write_allocs += guard.count();
  }
  std::printf("allocations over 1000 ticks after a 500-tick warm-up: Read %lld, Write %lld\n",
              static_cast<long long>(read_allocs), static_cast<long long>(write_allocs));
  EXPECT_EQ(read_allocs, 0);
  EXPECT_EQ(write_allocs, 0);  // Stand::Step's PD assigns into sized vectors: no allocation
}

}  // namespace
