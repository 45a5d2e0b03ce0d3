// reference_t <-> wbc::ControllerReference (daemon/reference_convert.h): the hand's force row
// crosses in both directions, and a mode the message type does not know never becomes an enum
// value of its own.

#include "daemon/reference_convert.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace wbcd {
namespace {

const Eigen::VectorXd kPosture = Eigen::VectorXd::Zero(22);

TEST(ReferenceConvert, TheForceRowRoundTrips) {
  for (const wbc::HandForceMode mode :
       {wbc::HandForceMode::kNone, wbc::HandForceMode::kRegulate, wbc::HandForceMode::kLimit}) {
    wbc::ControllerReference in;
    in.posture = kPosture;
    in.hand_force_mode = mode;
    in.hand_force_axis_W = Eigen::Vector3d(0.6, -0.8, 0.0);
    in.hand_force_n = 12.25;
    in.p_WE = Eigen::Vector3d(0.5, 0.1, 0.8);
    const WheelModes wheels = {reference_t::WHEEL_DRIVE, reference_t::WHEEL_HOLD,
                               reference_t::WHEEL_DRIVE, reference_t::WHEEL_HOLD};
    reference_t msg{};
    ToLcm(in, wheels, &msg);
    EXPECT_EQ(msg.hand_force_mode, static_cast<std::int8_t>(mode));
    EXPECT_EQ(msg.hand_force_axis_W[1], -0.8);
    EXPECT_EQ(msg.hand_force_n, 12.25);
    // Over the wire, as the planner publishes it and the daemon reads it.
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    ASSERT_EQ(msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
              static_cast<int>(bytes.size()));
    reference_t wire{};
    ASSERT_EQ(wire.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
              static_cast<int>(bytes.size()));
    wbc::ControllerReference out;
    WheelModes wheels_out{};
    FromLcm(wire, kPosture, &out, &wheels_out);
    EXPECT_EQ(out.hand_force_mode, mode);
    EXPECT_EQ(out.hand_force_axis_W, in.hand_force_axis_W);
    EXPECT_EQ(out.hand_force_n, in.hand_force_n);
    EXPECT_EQ(out.p_WE, in.p_WE);
    EXPECT_EQ(wheels_out, wheels);
  }
}

TEST(ReferenceConvert, AnUnknownModeIsTheRowOff) {
  reference_t msg{};
  msg.quat_WB_xyzw[3] = msg.quat_WE_xyzw[3] = 1.0;
  msg.hand_force_axis_W[2] = 1.0;
  msg.hand_force_n = 5.0;
  for (const int bad : {3, 7, -1, 127, -128}) {
    msg.hand_force_mode = static_cast<std::int8_t>(bad);
    wbc::ControllerReference out;
    out.hand_force_mode = wbc::HandForceMode::kRegulate;
    WheelModes wheels{};
    FromLcm(msg, kPosture, &out, &wheels);
    EXPECT_EQ(out.hand_force_mode, wbc::HandForceMode::kNone) << bad;
  }
}

}  // namespace
}  // namespace wbcd
