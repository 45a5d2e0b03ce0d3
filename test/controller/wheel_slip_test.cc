// Slip of each wheel from the kinematics (wbc/controller/wheel_slip.h): zero for rolling without
// slip, the contact point's speed for a locked or spinning wheel, and the flag's hysteresis in
// level and time, on TowrISIR translated over flat ground.

#include "wbc/controller/wheel_slip.h"

#include <gtest/gtest.h>

#include "daemon/config/config.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/dynamics/kinematics.h"

namespace {

constexpr double kRadius = 0.1;  // [m]
constexpr std::array<bool, 4> kAllDown = {true, true, true, true};

class WheelSlipTest : public ::testing::Test {
 protected:
  WheelSlipTest()
      : robot_(wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml")),
        ws_(robot_.model) {
    const char* wheels[4] = {"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};
    for (std::size_t k = 0; k < 4; ++k) {
      bodies_[k] = robot_.model.FindJoint(wheels[k]);
      normals_[k] = Eigen::Vector3d::UnitZ();
    }
    q_ = robot_.model.NeutralConfiguration();
    v_ = Eigen::VectorXd::Zero(robot_.model.nv());
  }

  // The base translating at `speed` along x (the neutral base is level, its axes the world's),
  // each wheel turning at `roll_fraction` of the rate of rolling without slip; `ticks` ticks.
  void Drive(double speed, double roll_fraction, int ticks,
             const std::array<bool, 4>& contact = kAllDown) {
    v_.setZero();
    v_(3) = speed;
    wbc::ForwardKinematics(robot_.model, q_, v_, &ws_);
    for (std::size_t k = 0; k < 4; ++k) {
      const auto b = static_cast<std::size_t>(bodies_[k]);
      const Eigen::Vector3d a = ws_.X_WB[b].rotation() * robot_.model.bodies()[b].axis_B;
      // Rolling along t = a x z at v: qd = v (a x z).x / r.
      v_(robot_.model.bodies()[b].v_index) =
          roll_fraction * speed * a.cross(normals_[k]).x() / kRadius;
    }
    wbc::ForwardKinematics(robot_.model, q_, v_, &ws_);
    for (int i = 0; i < ticks; ++i) {
      slip_.Update(robot_.model, ws_, bodies_, contact, normals_, kRadius);
    }
  }

  wbcd::LoadedRobot robot_;
  wbc::Workspace ws_;
  std::array<int, 4> bodies_{};
  std::array<Eigen::Vector3d, 4> normals_{};
  Eigen::VectorXd q_, v_;
  wbc::SlipDetectionParams params_;  // the defaults: on 0.05, off 0.02 m/s, 5 and 50 ticks
  wbc::WheelSlip slip_{params_};
};

TEST_F(WheelSlipTest, RollingWithoutSlipIsNoSlip) {
  Drive(1.0, 1.0, 200);
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT(slip_.slip_speed(k), 1e-9) << k;
    EXPECT_FALSE(slip_.slipping(k)) << k;
    EXPECT_EQ(slip_.slip_ticks(k), 0) << k;
    EXPECT_EQ(slip_.friction_scale(k), 1.0) << k;
  }
}

TEST_F(WheelSlipTest, LockedWheelsSlideAtTheBaseSpeedAndAreFlaggedAfterConfirmTicks) {
  Drive(0.2, 0.0, params_.confirm_ticks - 1);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(slip_.slip_speed(k), 0.2, 1e-9) << k;
    // Locked: slower than rolling, a negative longitudinal slip of the base speed.
    EXPECT_NEAR(slip_.slip_longitudinal(k), -0.2, 1e-9) << k;
    EXPECT_FALSE(slip_.slipping(k)) << k;  // one tick short
  }
  Drive(0.2, 0.0, 1);
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(slip_.slipping(k)) << k;
    EXPECT_EQ(slip_.slip_onsets(k), 1) << k;
    EXPECT_EQ(slip_.slip_ticks(k), 1) << k;
    EXPECT_EQ(slip_.friction_scale(k), params_.friction_scale) << k;
  }
  Drive(0.2, 0.0, 9);
  EXPECT_EQ(slip_.slip_ticks(2), 10);
  EXPECT_EQ(slip_.slip_onsets(2), 1);
}

TEST_F(WheelSlipTest, SpinningWheelsHaveAPositiveLongitudinalSlip) {
  Drive(0.5, 1.4, 1);  // 40 % faster than rolling: 0.2 m/s at the contact point
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(slip_.slip_longitudinal(k), 0.2, 1e-9) << k;
}

TEST_F(WheelSlipTest, TheFlagHasHysteresisInLevelAndTime) {
  Drive(0.2, 0.0, params_.confirm_ticks);
  ASSERT_TRUE(slip_.slipping(0));
  // Between the two levels (0.03 m/s): still slipping, however long.
  Drive(0.03, 0.0, 500);
  EXPECT_TRUE(slip_.slipping(0));
  // Rolling again: cleared after release_ticks below the lower level, not one tick earlier.
  Drive(1.0, 1.0, params_.release_ticks - 1);
  EXPECT_TRUE(slip_.slipping(0));
  Drive(1.0, 1.0, 1);
  EXPECT_FALSE(slip_.slipping(0));
  EXPECT_EQ(slip_.friction_scale(0), 1.0);
  EXPECT_EQ(slip_.slip_onsets(0), 1);
  // Short bursts above the upper level, each shorter than confirm_ticks: never raised.
  for (int i = 0; i < 20; ++i) {
    Drive(0.2, 0.0, params_.confirm_ticks - 1);
    Drive(1.0, 1.0, 1);
  }
  EXPECT_FALSE(slip_.slipping(0));
  EXPECT_EQ(slip_.slip_onsets(0), 1);
}

TEST_F(WheelSlipTest, AWheelOutOfContactIsNotSlipping) {
  Drive(0.2, 0.0, params_.confirm_ticks);
  ASSERT_TRUE(slip_.slipping(1));
  Drive(0.2, 0.0, 1, {true, false, true, true});
  EXPECT_FALSE(slip_.slipping(1));
  EXPECT_EQ(slip_.slip_speed(1), 0.0);
  EXPECT_TRUE(slip_.slipping(0));
  // Reset clears the flags but keeps the totals (the daemon publishes them since start).
  slip_.Reset();
  EXPECT_FALSE(slip_.slipping(0));
  EXPECT_EQ(slip_.slip_ticks(0), 2);  // the tick it was raised and the next
}

TEST_F(WheelSlipTest, UpdateAllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  Drive(0.2, 0.0, 1);
  wbcd::test::NoAllocGuard guard;
  wbcd::test::SetEigenMallocAllowed(false);
  for (int i = 0; i < 20; ++i) {
    slip_.Update(robot_.model, ws_, bodies_, {i % 2 == 0, true, true, true}, normals_, kRadius);
  }
  slip_.Reset();
  wbcd::test::SetEigenMallocAllowed(true);
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
