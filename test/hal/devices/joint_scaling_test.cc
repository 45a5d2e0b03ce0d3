// JointScaling: counts, velocity, per-mille and INT16 torque, with direction and offset, round
// trips and saturation.
#include "hal/devices/joint_scaling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "hal/devices/saturate.h"

namespace {

using namespace hal::devices;  // NOLINT(build/namespaces): test of this namespace only

JointScaling Wheel() {
  // A 19-bit encoder behind a 10:1 gear, counted the other way round, zero at 0.5 rad.
  JointScaling s;
  s.counts_per_rad = (1 << 19) * 10.0 / (2.0 * std::numbers::pi);
  s.direction = -1;
  s.offset_rad = 0.5;
  s.rated_torque_nm = 20.0;
  s.max_torque_nm = 40.0;
  s.nm_per_lsb = 0.01;
  return s;
}

TEST(JointScaling, PositionConventionAndRoundTrip) {
  JointScaling s;
  s.counts_per_rad = 1000.0;
  s.direction = -1;
  s.offset_rad = 0.5;
  // q_model = direction * counts / counts_per_rad + offset.
  EXPECT_DOUBLE_EQ(PositionFromCounts(s, 1000), -0.5);
  EXPECT_DOUBLE_EQ(PositionFromCounts(s, 0), 0.5);
  EXPECT_EQ(CountsFromPosition(s, -0.5), 1000);
  EXPECT_EQ(CountsFromPosition(s, 0.5), 0);

  const JointScaling w = Wheel();
  for (double q : {-3.0, -0.1234, 0.0, 0.5, 1.0, 2.9}) {
    const std::int32_t c = CountsFromPosition(w, q);
    EXPECT_NEAR(PositionFromCounts(w, c), q, 0.5 / w.counts_per_rad) << q;
  }
  for (std::int32_t c : {-123456, 0, 1, 7654321}) {
    EXPECT_EQ(CountsFromPosition(w, PositionFromCounts(w, c)), c);
  }
}

TEST(JointScaling, PositionSaturatesAtInt32) {
  JointScaling s;
  s.counts_per_rad = 1e6;
  EXPECT_EQ(CountsFromPosition(s, 1e4), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(CountsFromPosition(s, -1e4), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(CountsFromPosition(s, std::nan("")), 0);
}

TEST(JointScaling, VelocityHasDirectionButNoOffset) {
  const JointScaling w = Wheel();
  EXPECT_DOUBLE_EQ(VelocityFromCounts(w, 0), 0.0);
  const std::int32_t c = CountsFromVelocity(w, 10.0);
  EXPECT_LT(c, 0);  // direction -1
  EXPECT_NEAR(VelocityFromCounts(w, c), 10.0, 1.0 / w.counts_per_rad);
  // 5000 rad/s at 834 430 counts/rad (4.2e9 counts/s) is beyond INT32: saturates, never wraps.
  EXPECT_EQ(CountsFromVelocity(w, -5000.0), std::numeric_limits<std::int32_t>::max());
}

TEST(JointScaling, PermilleWithDirectionAndSaturation) {
  JointScaling s = Wheel();
  EXPECT_EQ(PermilleFromTorque(s, 10.0), -500);  // 10 / 20 N m, direction -1
  EXPECT_DOUBLE_EQ(TorqueFromPermille(s, -500), 10.0);
  for (double tau : {-39.9, -1.234, 0.0, 0.3, 25.0}) {
    EXPECT_NEAR(TorqueFromPermille(s, PermilleFromTorque(s, tau)), tau, 0.5e-3 * s.rated_torque_nm)
        << tau;
  }
  // max_torque_nm = 40 N m: 100 N m is sent as 40 N m.
  EXPECT_EQ(PermilleFromTorque(s, 100.0), -2000);
  EXPECT_EQ(PermilleFromTorque(s, -100.0), 2000);
  // A max beyond what INT16 per-mille can express: saturates at INT16, never wraps.
  s.rated_torque_nm = 1.0;
  s.max_torque_nm = 1e3;
  s.direction = 1;
  EXPECT_EQ(PermilleFromTorque(s, 500.0), 32767);
  EXPECT_EQ(PermilleFromTorque(s, -500.0), -32768);
  EXPECT_EQ(PermilleFromTorque(s, std::nan("")), 0);
  EXPECT_EQ(PermilleFromTorque(s, std::numeric_limits<double>::infinity()), 32767);
}

TEST(JointScaling, HydraulicInt16Torque) {
  JointScaling s;
  s.nm_per_lsb = 0.01;
  s.max_torque_nm = 250.0;
  s.direction = -1;
  EXPECT_EQ(Int16FromTorque(s, 123.45), -12345);
  EXPECT_DOUBLE_EQ(TorqueFromInt16(s, -12345), 123.45);
  EXPECT_EQ(Int16FromTorque(s, 400.0), -25000);  // clamped at max_torque_nm first
  s.max_torque_nm = 1000.0;
  EXPECT_EQ(Int16FromTorque(s, 400.0), -32768);  // then at INT16
  EXPECT_EQ(Int16FromTorque(s, -400.0), 32767);
  EXPECT_DOUBLE_EQ(ModelTorqueFromDevice(s, 3.0), -3.0);
  EXPECT_DOUBLE_EQ(DeviceTorqueFromModel(s, ModelTorqueFromDevice(s, 3.0)), 3.0);
}

TEST(JointScaling, Validity) {
  EXPECT_TRUE(IsValid(Wheel()));
  JointScaling s = Wheel();
  s.direction = 0;
  EXPECT_FALSE(IsValid(s));
  s = Wheel();
  s.counts_per_rad = -1.0;
  EXPECT_FALSE(IsValid(s));
  s = Wheel();
  s.rated_torque_nm = 0.0;
  EXPECT_FALSE(IsValid(s));
  s = Wheel();
  s.offset_rad = std::nan("");
  EXPECT_FALSE(IsValid(s));
}

TEST(Saturate, RoundsHalfAwayAndClamps) {
  EXPECT_EQ(SaturateToInt16(1.5), 2);
  EXPECT_EQ(SaturateToInt16(-1.5), -2);
  EXPECT_EQ(SaturateToInt16(32767.4), 32767);
  EXPECT_EQ(SaturateToInt16(32768.0), 32767);
  EXPECT_EQ(SaturateToInt16(-40000.0), -32768);
  EXPECT_EQ(SaturateToUint16(-3.0), 0);
  EXPECT_EQ(SaturateToInt32(3e9), std::numeric_limits<std::int32_t>::max());
  static_assert(SaturateRound<std::int16_t>(70000.0) == 32767);
  static_assert(noexcept(SaturateToInt16(0.0)));
}

}  // namespace
