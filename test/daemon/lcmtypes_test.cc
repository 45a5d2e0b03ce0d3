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

namespace {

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

// Distinct, non-trivial values: k-th call gives a different number with a fractional part.
struct Filler {
  double next = 0.0;
  double operator()() { return next += 1.25; }
};

template <typename T, std::size_t M>
void Fill(T (&a)[M], Filler* f) {
  for (auto& x : a) {
    if constexpr (std::is_array_v<T>) {
      Fill(x, f);
    } else {
      x = static_cast<T>((*f)());
    }
  }
}

robot_state_t MakeRobotState() {
  Filler f;
  robot_state_t m{};
  m.utime = 1'700'000'123'456;
  m.tick = 123'456'789;
  m.mode = wbcd::wbc_status_t::MODE_ACTIVE;
  Fill(m.q, &f);
  Fill(m.qd, &f);
  Fill(m.tau_measured, &f);
  Fill(m.tau_commanded, &f);
  Fill(m.p_WB, &f);
  Fill(m.quat_WB_xyzw, &f);
  Fill(m.w_WB_B, &f);
  Fill(m.v_WBo_B, &f);
  Fill(m.f_contact_W, &f);
  m.wheel_in_contact[0] = true;
  m.wheel_in_contact[2] = true;
  return m;
}

reference_t MakeReference() {
  Filler f;
  reference_t m{};
  m.utime = 42;
  m.seq = 7;
  m.validity_us = 50'000;
  Fill(m.p_WG, &f);
  Fill(m.v_WG, &f);
  Fill(m.a_WG, &f);
  Fill(m.w_G, &f);
  Fill(m.quat_WB_xyzw, &f);
  Fill(m.w_WB_W, &f);
  m.wheel_mode[1] = reference_t::WHEEL_DRIVE;
  m.wheel_mode[3] = reference_t::WHEEL_DRIVE;
  Fill(m.q_wheel, &f);
  Fill(m.qd_wheel, &f);
  Fill(m.qdd_wheel, &f);
  Fill(m.p_WE, &f);
  Fill(m.v_WE, &f);
  Fill(m.a_WE, &f);
  Fill(m.quat_WE_xyzw, &f);
  Fill(m.w_WE, &f);
  Fill(m.dw_WE, &f);
  Fill(m.suspension_x_B, &f);
  m.use_arm_posture = true;
  Fill(m.q_arm_posture, &f);
  return m;
}

wbcd::command_t MakeCommand() {
  wbcd::command_t m{};
  m.utime = 99;
  m.seq = 3;
  m.request = wbcd::command_t::REQUEST_ESTOP;
  m.source = "operator";
  return m;
}

wbcd::wbc_status_t MakeWbcStatus() {
  wbcd::wbc_status_t m{};
  m.utime = 1000;
  m.tick = 1;
  m.mode = wbcd::wbc_status_t::MODE_DAMPING;
  m.previous_mode = wbcd::wbc_status_t::MODE_ACTIVE;
  m.reason = wbcd::wbc_status_t::REASON_STALE_REFERENCE;
  m.transition_utime = 900;
  m.transition_tick = 2;
  m.transitions = 3;
  m.reason_text = "no valid reference for 120 ms";
  m.controller_status = 3;
  m.qp_status = 2;
  m.qp_iterations = 17;
  m.qp_active_constraints = 5;
  m.qp_consecutive_failures = 4;
  m.qp_time_us = 61.5;
  m.qp_time_max_us = 99.25;
  m.num_tasks = 3;
  m.task_name = {"com", "wheels", "end_effector"};
  m.task_error = {0.5, 1.5, 2.5};
  m.tick_time_us = 80.5;
  m.tick_time_max_us = 120.75;
  m.period_min_us = 950.0;
  m.period_max_us = 1100.0;
  m.wakeup_latency_max_us = 60.0;
  m.overruns = 11;
  m.overrun_streak = 1;
  m.references_accepted = 1000;
  m.references_rejected_decode = 1;
  m.references_rejected_nan = 2;
  m.references_rejected_range = 3;
  m.references_rejected_rate = 4;
  m.references_rejected_seq = 5;
  m.reference_age_us = 120'000;
  m.commands_accepted = 6;
  m.commands_rejected = 7;
  m.state_ring_dropped = 8;
  m.reference_mailbox_overwritten = 9;
  return m;
}

wbcd::hal_status_t MakeHalStatus() {
  wbcd::hal_status_t m{};
  m.utime = 5;
  m.tick = 6;
  m.backend = wbcd::hal_status_t::BACKEND_CAN;
  m.read_failures = 1;
  m.write_failures = 2;
  m.num_devices = 2;
  m.device_name = {"lf_wheel", "lf_hfe"};
  m.device_state = {wbcd::hal_status_t::DEVICE_ENABLED, wbcd::hal_status_t::DEVICE_FAULT};
  m.device_error_code = {0, 0x2310};
  m.device_age_us = {900, 15'000};
  m.device_timeouts = {0, 3};
  m.device_emcy_count = {0, 1};
  m.device_rx_frames = {100'000, 99'000};
  m.num_buses = 1;
  m.bus_name = {"can0"};
  m.bus_state = {wbcd::hal_status_t::BUS_ERROR_PASSIVE};
  m.bus_rx_frames = {1'000'000};
  m.bus_tx_frames = {2'000'000};
  m.bus_error_frames = {12};
  m.bus_tx_dropped = {1};
  m.bus_load = {0.42};
  return m;
}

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
  ExpectTruncationRejected(m);
  ExpectFingerprintRejected<wbcd::hal_status_t>(m);
}

TEST(LcmTypes, HalStatus) {
  const wbcd::hal_status_t m = MakeHalStatus();
  const wbcd::hal_status_t d = RoundTrip(m);
  ASSERT_EQ(d.device_name.size(), 2u);
  EXPECT_EQ(d.device_name[1], "lf_hfe");
  EXPECT_EQ(d.device_state[1], wbcd::hal_status_t::DEVICE_FAULT);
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
