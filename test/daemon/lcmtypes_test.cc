// Every wbcd LCM type survives encode -> decode unchanged, is rejected under another type's
// fingerprint, and is rejected when truncated. No network: encode/decode only.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>
#include <wbcd/command_t.hpp>
#include <wbcd/hal_status_t.hpp>
#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

#include "test/daemon/lcmtypes_samples.h"
#include "wbc/controller/controller_io.h"

namespace {

using wbcd::test::MakeCommand;
using wbcd::test::MakeHalStatus;
using wbcd::test::MakeReference;
using wbcd::test::MakeRobotState;
using wbcd::test::MakeWbcStatus;

template <typename Array>
constexpr std::int32_t Extent() {
  return static_cast<std::int32_t>(std::extent_v<Array>);
}

// lcm-gen 1.3.1 accepts no const as an array size, so the .lcm files repeat the constants as
// literals: these checks keep the two in step.
using wbcd::reference_t;
using wbcd::robot_state_t;
// lcm-gen 1.3.1 emits int32 constants as unnamed enums (int8 ones as constexpr members): I()
// turns them into plain integers for arithmetic across enums.
constexpr std::int32_t I(std::int32_t v) { return v; }
static_assert(I(robot_state_t::NUM_JOINTS) == I(robot_state_t::NUM_LEG_JOINTS) +
                                                  I(robot_state_t::NUM_WHEELS) +
                                                  I(robot_state_t::NUM_ARM_JOINTS));
static_assert(I(robot_state_t::WHEEL_OFFSET) ==
              I(robot_state_t::LEG_OFFSET) + I(robot_state_t::NUM_LEG_JOINTS));
static_assert(I(robot_state_t::ARM_OFFSET) ==
              I(robot_state_t::WHEEL_OFFSET) + I(robot_state_t::NUM_WHEELS));
static_assert(Extent<decltype(robot_state_t::q)>() == robot_state_t::NUM_JOINTS);
static_assert(Extent<decltype(robot_state_t::qd)>() == robot_state_t::NUM_JOINTS);
static_assert(Extent<decltype(robot_state_t::tau_measured)>() == robot_state_t::NUM_JOINTS);
static_assert(Extent<decltype(robot_state_t::tau_commanded)>() == robot_state_t::NUM_JOINTS);
static_assert(Extent<decltype(robot_state_t::f_contact_W)>() == robot_state_t::NUM_WHEELS);
static_assert(Extent<decltype(robot_state_t::wheel_in_contact)>() == robot_state_t::NUM_WHEELS);
static_assert(I(reference_t::NUM_WHEELS) == I(robot_state_t::NUM_WHEELS));
static_assert(I(reference_t::NUM_ARM_JOINTS) == I(robot_state_t::NUM_ARM_JOINTS));
static_assert(Extent<decltype(reference_t::wheel_mode)>() == reference_t::NUM_WHEELS);
static_assert(Extent<decltype(reference_t::q_wheel)>() == reference_t::NUM_WHEELS);
static_assert(Extent<decltype(reference_t::qd_wheel)>() == reference_t::NUM_WHEELS);
static_assert(Extent<decltype(reference_t::qdd_wheel)>() == reference_t::NUM_WHEELS);
static_assert(Extent<decltype(reference_t::suspension_x_B)>() == reference_t::NUM_WHEELS);
static_assert(Extent<decltype(reference_t::q_arm_posture)>() == reference_t::NUM_ARM_JOINTS);
static_assert(Extent<decltype(reference_t::hand_force_axis_W)>() == 3);
// The hand force modes are the controller's (daemon/reference_convert.cc maps one to the other
// by name; these keep the numbers the same, so that a log reads the same either way).
static_assert(reference_t::HAND_FORCE_NONE == static_cast<int>(wbc::HandForceMode::kNone));
static_assert(reference_t::HAND_FORCE_REGULATE == static_cast<int>(wbc::HandForceMode::kRegulate));
static_assert(reference_t::HAND_FORCE_LIMIT == static_cast<int>(wbc::HandForceMode::kLimit));

template <typename Msg>
std::vector<std::uint8_t> Encode(const Msg& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

// encode -> decode -> encode gives the same bytes: every field, including the variable arrays
// and strings, came back. The typed spot checks below make sure it is not trivially so.
template <typename Msg>
Msg RoundTrip(const Msg& original) {
  const std::vector<std::uint8_t> bytes = Encode(original);
  Msg decoded{};
  EXPECT_EQ(decoded.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  EXPECT_EQ(Encode(decoded), bytes) << Msg::getTypeName();
  return decoded;
}

// Every proper prefix of the encoding is rejected (decode < 0): a message cut short by the
// network or a broken log never decodes into a half-filled value.
template <typename Msg>
void ExpectTruncationRejected(const Msg& original) {
  const std::vector<std::uint8_t> bytes = Encode(original);
  for (std::size_t len = 0; len < bytes.size(); ++len) {
    Msg decoded{};
    EXPECT_LT(decoded.decode(bytes.data(), 0, static_cast<int>(len)), 0)
        << Msg::getTypeName() << " decoded from " << len << " of " << bytes.size() << " bytes";
  }
}

// Decoding the bytes of one type as another fails on the 8-byte fingerprint.
template <typename Wrong, typename Msg>
void ExpectFingerprintRejected(const Msg& original) {
  static_assert(!std::is_same_v<Wrong, Msg>);
  const std::vector<std::uint8_t> bytes = Encode(original);
  Wrong decoded{};
  EXPECT_LT(decoded.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0)
      << Msg::getTypeName() << " decoded as " << Wrong::getTypeName();
  EXPECT_NE(Wrong::getHash(), Msg::getHash());
}

TEST(LcmTypes, RobotState) {
  const robot_state_t m = MakeRobotState();
  const robot_state_t d = RoundTrip(m);
  EXPECT_EQ(d.tick, m.tick);
  EXPECT_EQ(d.mode, wbcd::wbc_status_t::MODE_ACTIVE);
  EXPECT_EQ(d.q[21], m.q[21]);
  EXPECT_EQ(d.f_contact_W[3][2], m.f_contact_W[3][2]);
  EXPECT_TRUE(d.wheel_in_contact[2]);
  EXPECT_FALSE(d.wheel_in_contact[1]);
  ExpectTruncationRejected(m);
  ExpectFingerprintRejected<reference_t>(m);
  // Fixed size: 2 int64, 1 int8, 4 x 22 + 3 + 4 + 3 + 3 + 12 doubles, 4 booleans, 8 of hash.
  EXPECT_EQ(m.getEncodedSize(), 8 + 8 + 8 + 1 + 8 * (4 * 22 + 3 + 4 + 3 + 3 + 12) + 4);
}

TEST(LcmTypes, Reference) {
  const reference_t m = MakeReference();
  const reference_t d = RoundTrip(m);
  EXPECT_EQ(d.seq, 7);
  EXPECT_EQ(d.validity_us, 50'000);
  EXPECT_EQ(d.wheel_mode[1], reference_t::WHEEL_DRIVE);
  EXPECT_EQ(d.q_arm_posture[5], m.q_arm_posture[5]);
  EXPECT_TRUE(d.use_arm_posture);
  EXPECT_EQ(d.hand_force_mode, reference_t::HAND_FORCE_LIMIT);
  EXPECT_EQ(d.hand_force_axis_W[2], m.hand_force_axis_W[2]);
  EXPECT_EQ(d.hand_force_n, 12.5);
  ExpectTruncationRejected(m);
  ExpectFingerprintRejected<robot_state_t>(m);
}

TEST(LcmTypes, Command) {
  const wbcd::command_t m = MakeCommand();
  const wbcd::command_t d = RoundTrip(m);
  EXPECT_EQ(d.request, wbcd::command_t::REQUEST_ESTOP);
  EXPECT_EQ(d.source, "operator");
  ExpectTruncationRejected(m);
  ExpectFingerprintRejected<reference_t>(m);
}

TEST(LcmTypes, WbcStatus) {
  const wbcd::wbc_status_t m = MakeWbcStatus();
  const wbcd::wbc_status_t d = RoundTrip(m);
  EXPECT_EQ(d.reason, wbcd::wbc_status_t::REASON_STALE_REFERENCE);
  EXPECT_EQ(d.reason_text, m.reason_text);
  ASSERT_EQ(d.task_name.size(), 3u);
  EXPECT_EQ(d.task_name[2], "end_effector");
  EXPECT_EQ(d.task_error[1], 1.5);
  EXPECT_EQ(d.hand_force_ticks, 600);
  ExpectTruncationRejected(m);
  ExpectFingerprintRejected<wbcd::hal_status_t>(m);
}

TEST(LcmTypes, HalStatus) {
  const wbcd::hal_status_t m = MakeHalStatus();
  const wbcd::hal_status_t d = RoundTrip(m);
  ASSERT_EQ(d.device_name.size(), 2u);
  EXPECT_EQ(d.device_name[1], "lf_hfe");
  EXPECT_EQ(d.device_state[1], wbcd::hal_status_t::DEVICE_FAULT);
  EXPECT_EQ(d.device_bad_frames[1], 7);
  EXPECT_EQ(d.device_resets[0], 1);
  EXPECT_EQ(d.bus_rx_dropped[0], 3);
  EXPECT_EQ(d.bus_bad_frames[0], 4);
  EXPECT_EQ(d.bus_load[0], 0.42);
  ExpectTruncationRejected(m);
  ExpectFingerprintRejected<wbcd::wbc_status_t>(m);
}

TEST(LcmTypes, FingerprintsAreDistinctAndStable) {
  const std::int64_t hashes[] = {robot_state_t::getHash(), reference_t::getHash(),
                                 wbcd::command_t::getHash(), wbcd::wbc_status_t::getHash(),
                                 wbcd::hal_status_t::getHash()};
  for (std::size_t i = 0; i < std::size(hashes); ++i) {
    for (std::size_t j = i + 1; j < std::size(hashes); ++j) EXPECT_NE(hashes[i], hashes[j]);
  }
  EXPECT_EQ(robot_state_t::getHash(), robot_state_t::getHash());
  EXPECT_STREQ(robot_state_t::getTypeName(), "robot_state_t");
}

}  // namespace
