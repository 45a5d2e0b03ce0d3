// The IMU and base position node codecs: round trips, saturation, status and PDO objects.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hal/devices/base_position_node.h"
#include "hal/devices/imu_node.h"

namespace {

using namespace hal::devices;  // NOLINT(build/namespaces): test of this namespace only

TEST(ImuCodec, RoundTrip) {
  ImuSample s;
  // A rotation of 0.7 rad about a tilted axis.
  const double h = 0.35, n = std::sqrt(1.0 + 4.0 + 9.0);
  s.q_WB_wxyz = {std::cos(h), std::sin(h) / n, 2 * std::sin(h) / n, -3 * std::sin(h) / n};
  s.w_WB_B = {0.1234, -5.4321, 31.0};
  s.status = {kSensorValid, 200};
  const ImuObjects o = EncodeImu(s);
  EXPECT_EQ(o.w_WB_B[0], 123);
  EXPECT_EQ(o.w_WB_B[1], -5432);
  EXPECT_EQ(o.status, (200 << 8) | kSensorValid);
  const ImuSample d = DecodeImu(o);
  double norm2 = 0.0;
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(d.q_WB_wxyz[i], s.q_WB_wxyz[i], 1.0 / 16384) << i;
    norm2 += d.q_WB_wxyz[i] * d.q_WB_wxyz[i];
  }
  EXPECT_NEAR(norm2, 1.0, 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(d.w_WB_B[i], s.w_WB_B[i], 0.5e-3);
  EXPECT_EQ(d.status.flags, kSensorValid);
  EXPECT_EQ(d.status.sequence, 200);
}

TEST(ImuCodec, UnitQuaternionNeverSaturatesAngularVelocityDoes) {
  ImuSample s;
  s.q_WB_wxyz = {-1.0, 0.0, 0.0, 0.0};
  s.status.flags = kSensorValid;
  ImuObjects o = EncodeImu(s);
  EXPECT_EQ(o.q_WB_wxyz[0], -16384);
  EXPECT_EQ(o.status & kSensorSaturated, 0);
  s.w_WB_B = {40.0, -40.0, std::nan("")};
  o = EncodeImu(s);
  EXPECT_EQ(o.w_WB_B[0], 32767);
  EXPECT_EQ(o.w_WB_B[1], -32768);
  EXPECT_EQ(o.w_WB_B[2], 0);
  EXPECT_NE(o.status & kSensorSaturated, 0);
  EXPECT_NE(o.status & kSensorValid, 0);
}

TEST(ImuCodec, ZeroQuaternionIsNotARotation) {
  ImuObjects o;
  o.status = PackSensorStatus({kSensorValid, 3});
  const ImuSample d = DecodeImu(o);
  EXPECT_EQ(d.q_WB_wxyz[0], 1.0);
  EXPECT_EQ(d.status.flags & kSensorValid, 0);
  EXPECT_EQ(d.status.sequence, 3);
}

TEST(BasePositionCodec, RoundTripAndSaturation) {
  BasePositionSample s;
  s.p_WBo_W = {12.3456, -0.00004, 0.4735};
  s.v_WBo_W = {1.0, -0.2345, 0.0};
  s.status = {kSensorValid, 17};
  BasePositionObjects o = EncodeBasePosition(s);
  EXPECT_EQ(o.p_WBo_W[0], 123456);
  EXPECT_EQ(o.p_WBo_W[1], 0);
  EXPECT_EQ(o.v_WBo_W[0], 1000);
  EXPECT_EQ(o.status & kSensorSaturated, 0);
  const BasePositionSample d = DecodeBasePosition(o);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(d.p_WBo_W[i], s.p_WBo_W[i], 0.5e-4);
    EXPECT_NEAR(d.v_WBo_W[i], s.v_WBo_W[i], 0.5e-3);
  }
  EXPECT_EQ(d.status.sequence, 17);

  s.p_WBo_W = {1e6, -1e6, 0.0};  // 1000 km: beyond +-214.7 km
  s.v_WBo_W = {50.0, 0.0, -50.0};
  o = EncodeBasePosition(s);
  EXPECT_EQ(o.p_WBo_W[0], std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(o.p_WBo_W[1], std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(o.v_WBo_W[0], 32767);
  EXPECT_EQ(o.v_WBo_W[2], -32768);
  EXPECT_NE(o.status & kSensorSaturated, 0);
}

TEST(SensorStatus, PackUnpack) {
  const SensorStatus s = UnpackSensorStatus(PackSensorStatus({kSensorError, 255}));
  EXPECT_EQ(s.flags, kSensorError);
  EXPECT_EQ(s.sequence, 255);
}

TEST(SensorProfiles, PdoObjects) {
  int imu_bits = 0, base_bits = 0;
  for (const auto& o : imu::kTpdoObjects) imu_bits += o.bit_length;
  for (const auto& o : base_position::kTpdoObjects) base_bits += o.bit_length;
  EXPECT_EQ(imu_bits, 128);   // two classical TPDOs
  EXPECT_EQ(base_bits, 160);  // three (20 bytes)
  EXPECT_EQ(MappingEntry(imu::kTpdoObjects[4]), 0x22010110u);
  EXPECT_EQ(MappingEntry(base_position::kTpdoObjects[2]), 0x23000320u);
}

}  // namespace
