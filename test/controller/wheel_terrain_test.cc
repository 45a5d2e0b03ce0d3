// The terrain under the wheels from the kinematics (wbc/controller/wheel_terrain.h): the contact
// normal from the wheel centres' velocity, its bounds, and the wheel angle beyond the flat-ground
// reference, on TowrISIR translated along a known slope.

#include "wbc/controller/wheel_terrain.h"

#include <gtest/gtest.h>

#include <cmath>

#include "daemon/config/config.h"
#include "test/support/no_alloc_guard.h"
#include "wbc/dynamics/kinematics.h"

namespace {

constexpr double kDt = 1e-3;     // [s]
constexpr double kRadius = 0.1;  // [m]
constexpr std::array<bool, 4> kAllDown = {true, true, true, true};

class WheelTerrainTest : public ::testing::Test {
 protected:
  WheelTerrainTest()
      : robot_(wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml")),
        ws_(robot_.model) {
    const char* wheels[4] = {"lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};
    for (std::size_t k = 0; k < 4; ++k) bodies_[k] = robot_.model.FindJoint(wheels[k]);
    q_ = robot_.model.NeutralConfiguration();
    v_ = Eigen::VectorXd::Zero(robot_.model.nv());
  }

  // The robot translating at v_W (world = base axes: the neutral base is level), `ticks` ticks.
  void Drive(const Eigen::Vector3d& v_W, int ticks, const std::array<bool, 4>& contact = kAllDown) {
    v_.setZero();
    v_.segment<3>(3) = v_W;
    wbc::ForwardKinematics(robot_.model, q_, v_, &ws_);
    for (int i = 0; i < ticks; ++i) {
      terrain_.Update(robot_.model, ws_, bodies_, contact, Eigen::Vector3d::UnitZ(), kRadius, kDt);
    }
  }

  Eigen::Vector3d Axis(int k) const {
    const auto b = static_cast<std::size_t>(bodies_[static_cast<std::size_t>(k)]);
    return ws_.X_WB[b].rotation() * robot_.model.bodies()[b].axis_B;
  }

  wbcd::LoadedRobot robot_;
  wbc::Workspace ws_;
  std::array<int, 4> bodies_{};
  Eigen::VectorXd q_, v_;
  wbc::WheelTerrain terrain_;
};

TEST_F(WheelTerrainTest, SlopeNormalAndArcLengthFromTheCentreVelocity) {
  const double theta = 0.2;                                        // [rad], uphill along +x
  const Eigen::Vector3d v(std::cos(theta), 0.0, std::sin(theta));  // 1 m/s along the slope
  Drive(v, 300);                                                   // 30 filter time constants
  const Eigen::Vector3d n_expected(-std::sin(theta), 0.0, std::cos(theta));
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT((terrain_.normal(k) - n_expected).norm(), 1e-9) << k;
    // The wheel turns |v| / r about its axis a when rolling; the flat reference assumes
    // v_x / r. The sign is the axis's: a = +-y.
    const double sign = Axis(k).y() > 0.0 ? 1.0 : -1.0;
    EXPECT_NEAR(sign * terrain_.rate_offset()(k), (1.0 - std::cos(theta)) / kRadius, 1e-9) << k;
    // Integrated: at most the converged rate over the 300 ticks, more than over the last 250.
    const double offset = sign * terrain_.angle_offset()(k);
    EXPECT_LE(offset, 300 * kDt * (1.0 - std::cos(theta)) / kRadius + 1e-12) << k;
    EXPECT_GT(offset, 250 * kDt * (1.0 - std::cos(theta)) / kRadius) << k;
  }
}

TEST_F(WheelTerrainTest, FlatGroundLeavesTheReferenceExactly) {
  Drive(Eigen::Vector3d(1.0, 0.05, 0.0), 100);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(terrain_.normal(k), Eigen::Vector3d::UnitZ()) << k;
    EXPECT_EQ(terrain_.angle_offset()(k), 0.0) << k;
  }
}

TEST_F(WheelTerrainTest, TiltIsBoundedFromThePrior) {
  Drive(Eigen::Vector3d(0.1, 0.0, 1.0), 2000);  // a centre going straight up: a wall, or a fault
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(std::acos(terrain_.normal(k).z()), wbc::WheelTerrain::kMaxTilt, 1e-9) << k;
    EXPECT_NEAR(terrain_.normal(k).norm(), 1.0, 1e-12);
  }
}

TEST_F(WheelTerrainTest, SlowOrLiftedWheelsKeepTheirEstimate) {
  const double theta = 0.1;
  Drive(Eigen::Vector3d(std::cos(theta), 0.0, std::sin(theta)), 300);
  const Eigen::Vector3d n0 = terrain_.normal(0);
  const Eigen::Vector4d offset = terrain_.angle_offset();
  // Below the speed threshold: the normal stays, the offset goes on (at a rate near zero).
  Drive(Eigen::Vector3d(0.5 * wbc::WheelTerrain::kMinSpeed, 0.0, 0.0), 100);
  EXPECT_EQ(terrain_.normal(0), n0);
  // Lifted: nothing changes for that wheel, whatever its centre does.
  const Eigen::Vector4d offset1 = terrain_.angle_offset();
  Drive(Eigen::Vector3d(1.0, 0.0, -1.0), 100, {false, true, true, true});
  EXPECT_EQ(terrain_.normal(0), n0);
  EXPECT_EQ(terrain_.angle_offset()(0), offset1(0));
  EXPECT_EQ(terrain_.rate_offset()(0), 0.0);
  EXPECT_NE(terrain_.normal(1), n0);
  EXPECT_NE(offset1(0), 0.0);
  EXPECT_NE(offset(1), terrain_.angle_offset()(1));
}

TEST_F(WheelTerrainTest, ResetForgetsTheTerrain) {
  Drive(Eigen::Vector3d(1.0, 0.0, 0.2), 300);
  terrain_.Reset();
  EXPECT_EQ(terrain_.angle_offset(), Eigen::Vector4d::Zero());  // at once, before any Update
  Drive(Eigen::Vector3d::Zero(), 1);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(terrain_.normal(k), Eigen::Vector3d::UnitZ());
    EXPECT_EQ(terrain_.angle_offset()(k), 0.0);
  }
}

TEST_F(WheelTerrainTest, UpdateAllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "sanitizer build";
  Drive(Eigen::Vector3d(1.0, 0.0, 0.1), 1);
  wbcd::test::NoAllocGuard guard;
  wbcd::test::SetEigenMallocAllowed(false);
  Drive(Eigen::Vector3d(1.0, 0.0, 0.3), 10, {true, false, true, true});
  wbcd::test::SetEigenMallocAllowed(true);
  EXPECT_EQ(guard.count(), 0);
}

}  // namespace
