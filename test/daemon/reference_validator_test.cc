// ReferenceValidator: each rejection reason, its counter, and what an accepted reference does to
// the next sequence and rate checks.

#include "daemon/reference_validator.h"

#include <gtest/gtest.h>

#include <cstdint>

#include <cmath>
#include <limits>
#include <vector>

#include <wbcd/command_t.hpp>

namespace wbcd {
namespace {

constexpr std::int64_t kGapUs = 100'000;  // safety.reference_timeout_s = 0.1 s

// A plausible reference: standing at the nominal CoM height, arm in front, 10 ms horizon.
reference_t Valid(std::int64_t seq, std::int64_t utime_us) {
  reference_t r{};
  r.utime = utime_us;
  r.seq = seq;
  r.validity_us = 10'000;
  r.p_WG[2] = 0.4735;
  r.quat_WB_xyzw[3] = 1.0;
  r.quat_WE_xyzw[3] = 1.0;
  r.p_WE[0] = 0.5;
  r.p_WE[2] = 0.8;
  for (int i = 0; i < 4; ++i) r.wheel_mode[i] = reference_t::WHEEL_DRIVE;
  return r;
}

std::vector<std::uint8_t> Encode(const reference_t& r) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(r.getEncodedSize()));
  r.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

class ReferenceValidatorTest : public ::testing::Test {
 protected:
  ReferenceValidator v_{ReferenceLimits{}, kGapUs};
};

TEST_F(ReferenceValidatorTest, AcceptsAValidReferenceEncoded) {
  const std::vector<std::uint8_t> buf = Encode(Valid(1, 0));
  reference_t out;
  EXPECT_EQ(v_.CheckEncoded(buf.data(), static_cast<int>(buf.size()), 0, &out),
            ReferenceVerdict::kAccepted);
  EXPECT_EQ(out.seq, 1);
  EXPECT_EQ(v_.counters().accepted, 1);
}

TEST_F(ReferenceValidatorTest, RejectsWrongFingerprintTruncatedAndGarbage) {
  command_t cmd{};
  cmd.source = "test";
  std::vector<std::uint8_t> other(static_cast<std::size_t>(cmd.getEncodedSize()));
  cmd.encode(other.data(), 0, static_cast<int>(other.size()));
  reference_t out;
  EXPECT_EQ(v_.CheckEncoded(other.data(), static_cast<int>(other.size()), 0, &out),
            ReferenceVerdict::kDecode);
  std::vector<std::uint8_t> buf = Encode(Valid(1, 0));
  EXPECT_EQ(v_.CheckEncoded(buf.data(), static_cast<int>(buf.size()) - 1, 0, &out),
            ReferenceVerdict::kDecode);
  buf[0] ^= 0xff;  // the fingerprint's first byte
  EXPECT_EQ(v_.CheckEncoded(buf.data(), static_cast<int>(buf.size()), 0, &out),
            ReferenceVerdict::kDecode);
  EXPECT_EQ(v_.CheckEncoded(nullptr, 0, 0, &out), ReferenceVerdict::kDecode);
  EXPECT_EQ(v_.counters().rejected_decode, 4);
  EXPECT_EQ(v_.counters().accepted, 0);
}

TEST_F(ReferenceValidatorTest, RejectsNanAndInfinityInAnyField) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity()};
  int n = 0;
  for (const double x : bad) {
    std::vector<reference_t> cases(6, Valid(1, 0));
    cases[0].p_WG[1] = x;
    cases[1].v_WE[2] = x;
    cases[2].quat_WB_xyzw[0] = x;
    cases[3].qd_wheel[3] = x;
    cases[4].q_arm_posture[5] = x;
    cases[5].dw_WE[0] = x;
    for (const reference_t& r : cases) {
      EXPECT_EQ(v_.Check(r, 0), ReferenceVerdict::kNan) << n;
      ++n;
    }
  }
  EXPECT_EQ(v_.counters().rejected_nan, n);
  EXPECT_EQ(v_.counters().accepted, 0);
}

TEST_F(ReferenceValidatorTest, RejectsOutOfRangeValues) {
  std::vector<reference_t> cases(14, Valid(1, 0));
  cases[0].p_WG[2] = 0.05;             // CoM on the floor
  cases[1].p_WG[2] = 1.5;              // CoM too high
  cases[2].v_WG[0] = 5.0;              // 5 m/s
  cases[3].a_WE[1] = 100.0;            // 100 m/s^2
  cases[4].w_WB_W[2] = 10.0;           // 10 rad/s
  cases[5].quat_WB_xyzw[3] = 0.5;      // not unit
  cases[6].p_WE[0] = 3.0;              // 3 m from the CoM
  cases[7].qd_wheel[0] = 100.0;        // 100 rad/s
  cases[8].wheel_mode[2] = 7;          // no such mode
  cases[9].validity_us = 0;            // no horizon
  cases[10].validity_us = 60'000'000;  // a minute
  cases[11].suspension_x_B[1] = 2.0;
  cases[12].use_arm_posture = true;
  cases[12].q_arm_posture[0] = 90.0;  // degrees, not rad
  cases[13].p_WG[0] = 5000.0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(v_.Check(cases[i], 0), ReferenceVerdict::kRange) << i;
  }
  EXPECT_EQ(v_.counters().rejected_range, static_cast<std::int64_t>(cases.size()));
}

TEST_F(ReferenceValidatorTest, RejectsASequenceThatDoesNotIncrease) {
  EXPECT_EQ(v_.Check(Valid(10, 0), 0), ReferenceVerdict::kAccepted);
  EXPECT_EQ(v_.Check(Valid(10, 1000), 1000), ReferenceVerdict::kSequence);  // duplicate
  EXPECT_EQ(v_.Check(Valid(9, 2000), 2000), ReferenceVerdict::kSequence);   // backwards
  EXPECT_EQ(v_.Check(Valid(11, 3000), 3000), ReferenceVerdict::kAccepted);
  EXPECT_EQ(v_.Check(Valid(11, 4000), 4000), ReferenceVerdict::kSequence);  // duplicate
  EXPECT_EQ(v_.counters().rejected_seq, 3);
  EXPECT_EQ(v_.counters().accepted, 2);
}

TEST_F(ReferenceValidatorTest, OnePoisonedSequenceNumberLocksNobodyOutBeyondTheGap) {
  EXPECT_EQ(v_.Check(Valid(100, 0), 0), ReferenceVerdict::kAccepted);
  // Someone on the host injects seq = INT64_MAX: the planner's next ones are rejected ...
  EXPECT_EQ(v_.Check(Valid(INT64_MAX, 1000), 1000), ReferenceVerdict::kAccepted);
  EXPECT_EQ(v_.Check(Valid(101, 10'000), 10'000), ReferenceVerdict::kSequence);
  EXPECT_EQ(v_.Check(Valid(102, 20'000), 20'000), ReferenceVerdict::kSequence);
  // ... only until the stream has been silent for the gap timeout: then it starts afresh (a
  // restarted planner with small numbers too).
  EXPECT_EQ(v_.Check(Valid(103, 1000 + kGapUs + 1), 1000 + kGapUs + 1),
            ReferenceVerdict::kAccepted);
  EXPECT_EQ(v_.Check(Valid(104, 1000 + kGapUs + 2000), 1000 + kGapUs + 2000),
            ReferenceVerdict::kAccepted);
}

TEST_F(ReferenceValidatorTest, TheRateCheckUsesTheReceiveClockNotTheSendersUtime) {
  EXPECT_EQ(v_.Check(Valid(1, 0), 0), ReferenceVerdict::kAccepted);
  // 2 m ahead, 10 ms after the last one: a sender's utime 1000 s ahead buys nothing.
  reference_t ahead = Valid(2, 1'000'000'000);
  ahead.p_WG[0] = 2.0;
  EXPECT_EQ(v_.Check(ahead, 10'000), ReferenceVerdict::kRate);
  // The extremes of utime neither overflow (UBSan watches this test) nor change the verdict.
  ahead.utime = INT64_MIN;
  EXPECT_EQ(v_.Check(ahead, 20'000), ReferenceVerdict::kRate);
  ahead.utime = INT64_MAX;
  EXPECT_EQ(v_.Check(ahead, 30'000), ReferenceVerdict::kRate);
  ahead.p_WG[0] = 50.0;
  ahead.p_WE[0] = 50.5;  // the hand with it (a hand 50 m from the CoM is out of range)
  ahead.utime = INT64_MIN;
  EXPECT_EQ(v_.Check(ahead, 40'000), ReferenceVerdict::kRate);
  // A live stream allows at most the stream timeout's worth of motion between two receipts.
  reference_t slow = Valid(3, 0);
  slow.p_WG[0] = 3.0 * 0.09 + 0.009;  // 90 ms after the last accepted (at 0): allowed
  EXPECT_EQ(v_.Check(slow, 90'000), ReferenceVerdict::kAccepted);
}

TEST_F(ReferenceValidatorTest, AStreamResumesOnlyNearTheMeasuredRobot) {
  const double p_WG[3] = {1.0, 0.0, 0.4735};
  const double p_WE[3] = {1.5, 0.0, 0.8};
  v_.SetMeasured(p_WG, p_WE, 0);
  // The first reference of a stream 1.34 m ahead of the robot (a planner that caught up after
  // a stall): refused, and so are the ones after it while they stay far.
  reference_t far = Valid(1, 0);
  far.p_WG[0] = 1.0 + 1.34;
  far.p_WE[0] = 1.5 + 1.34;
  EXPECT_EQ(v_.Check(far, 1000), ReferenceVerdict::kResume);
  far.seq = 2;
  EXPECT_EQ(v_.Check(far, 2000), ReferenceVerdict::kResume);
  // Near the robot (within resume_tolerance_m = 5 cm): accepted, and the stream is live.
  reference_t near = Valid(3, 0);
  near.p_WG[0] = 1.03;
  near.p_WE[0] = 1.52;
  EXPECT_EQ(v_.Check(near, 3000), ReferenceVerdict::kAccepted);
  // The hand alone far away is refused too.
  v_.SetMeasured(p_WG, p_WE, 500'000);
  reference_t hand = Valid(4, 0);
  hand.p_WG[0] = 1.0;
  hand.p_WE[0] = 1.5;
  hand.p_WE[2] = 1.2;
  EXPECT_EQ(v_.Check(hand, 500'000), ReferenceVerdict::kResume);
  EXPECT_EQ(v_.counters().rejected_resume, 3);
  // A measurement older than the gap timeout is no base: the stream starts unchecked (the RT
  // thread's governor still limits it).
  EXPECT_EQ(v_.Check(far, 500'000 + kGapUs + 1), ReferenceVerdict::kAccepted);
}

TEST_F(ReferenceValidatorTest, RejectsAJumpBeyondTheRateLimits) {
  EXPECT_EQ(v_.Check(Valid(1, 0), 0), ReferenceVerdict::kAccepted);
  // 10 ms later: 3 m/s * 10 ms + 10 mm = 40 mm allowed.
  reference_t near = Valid(2, 10'000);
  near.p_WG[0] = 0.035;
  EXPECT_EQ(v_.Check(near, 10'000), ReferenceVerdict::kAccepted);
  reference_t far = Valid(3, 20'000);
  far.p_WG[0] = 0.035 + 0.05;
  EXPECT_EQ(v_.Check(far, 20'000), ReferenceVerdict::kRate);
  reference_t ee = Valid(4, 30'000);
  ee.p_WG[0] = 0.035;
  ee.p_WE[1] = 0.2;  // end effector 200 mm sideways in 20 ms
  EXPECT_EQ(v_.Check(ee, 30'000), ReferenceVerdict::kRate);
  EXPECT_EQ(v_.counters().rejected_rate, 2);
}

TEST_F(ReferenceValidatorTest, AfterAGapTheRateCheckStartsOver) {
  EXPECT_EQ(v_.Check(Valid(1, 0), 0), ReferenceVerdict::kAccepted);
  reference_t moved = Valid(2, 10'000);
  moved.p_WG[0] = 0.5;  // 0.5 m away
  EXPECT_EQ(v_.Check(moved, 10'000), ReferenceVerdict::kRate);
  // No accepted reference for longer than the gap timeout: judged on its own.
  EXPECT_EQ(v_.Check(moved, kGapUs + 1), ReferenceVerdict::kAccepted);
}

// The wall's row: 5 N along +y.
reference_t Pushing(std::int64_t seq, std::int8_t mode) {
  reference_t r = Valid(seq, 0);
  r.hand_force_mode = mode;
  r.hand_force_axis_W[1] = 1.0;
  r.hand_force_n = 5.0;
  return r;
}

TEST_F(ReferenceValidatorTest, AcceptsAForceRowInsideItsBounds) {
  EXPECT_EQ(v_.Check(Pushing(1, reference_t::HAND_FORCE_REGULATE), 0), ReferenceVerdict::kAccepted);
  reference_t edge = Pushing(2, reference_t::HAND_FORCE_LIMIT);
  edge.hand_force_axis_W[1] = 1.09;  // the controller's tolerance: |n| within 0.1 of 1
  edge.hand_force_n = ReferenceLimits{}.max_hand_force_n;
  EXPECT_EQ(v_.Check(edge, 1'000), ReferenceVerdict::kAccepted) << v_.reason();
  reference_t zero = Pushing(3, reference_t::HAND_FORCE_REGULATE);
  zero.hand_force_n = 0.0;
  EXPECT_EQ(v_.Check(zero, 2'000), ReferenceVerdict::kAccepted);
  // Off: the axis and the force are not used (the planner leaves the axis 0).
  reference_t off = Pushing(4, reference_t::HAND_FORCE_NONE);
  off.hand_force_axis_W[1] = 0.0;
  off.hand_force_n = -3.0;
  EXPECT_EQ(v_.Check(off, 3'000), ReferenceVerdict::kAccepted);
  EXPECT_STREQ(v_.reason(), "");
}

TEST_F(ReferenceValidatorTest, RejectsABadForceRowNamingTheField) {
  struct Case {
    reference_t r;
    ReferenceVerdict verdict;
    const char* reason;
  };
  std::vector<Case> cases;
  auto add = [&cases](reference_t r, ReferenceVerdict v, const char* reason) {
    cases.push_back({r, v, reason});
  };
  reference_t r = Pushing(1, 3);  // no such mode
  add(r, ReferenceVerdict::kRange, "hand_force_mode unknown");
  r = Pushing(1, -1);
  add(r, ReferenceVerdict::kRange, "hand_force_mode unknown");
  r = Pushing(1, reference_t::HAND_FORCE_REGULATE);
  r.hand_force_axis_W[1] = 0.0;  // no direction
  add(r, ReferenceVerdict::kRange, "hand_force_axis_W not a unit vector");
  r = Pushing(1, reference_t::HAND_FORCE_LIMIT);
  r.hand_force_axis_W[0] = 1.0;  // |n| = sqrt(2)
  add(r, ReferenceVerdict::kRange, "hand_force_axis_W not a unit vector");
  r = Pushing(1, reference_t::HAND_FORCE_REGULATE);
  r.hand_force_axis_W[1] = 0.89;
  add(r, ReferenceVerdict::kRange, "hand_force_axis_W not a unit vector");
  r = Pushing(1, reference_t::HAND_FORCE_REGULATE);
  r.hand_force_n = -0.5;  // a pull
  add(r, ReferenceVerdict::kRange, "hand_force_n negative");
  r = Pushing(1, reference_t::HAND_FORCE_LIMIT);
  r.hand_force_n = 50.5;  // above controller.hand_force.max_force_n (50)
  add(r, ReferenceVerdict::kRange, "hand_force_n above controller.hand_force.max_force_n");
  // Non-finite values are refused whatever the mode (a NaN is a broken sender).
  for (const std::int8_t mode : {reference_t::HAND_FORCE_NONE, reference_t::HAND_FORCE_REGULATE}) {
    r = Pushing(1, mode);
    r.hand_force_n = std::numeric_limits<double>::quiet_NaN();
    add(r, ReferenceVerdict::kNan, "hand_force_n");
    r = Pushing(1, mode);
    r.hand_force_n = std::numeric_limits<double>::infinity();
    add(r, ReferenceVerdict::kNan, "hand_force_n");
    r = Pushing(1, mode);
    r.hand_force_axis_W[2] = std::numeric_limits<double>::quiet_NaN();
    add(r, ReferenceVerdict::kNan, "hand_force_axis_W");
  }
  std::int64_t range = 0, nan = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(v_.Check(cases[i].r, 0), cases[i].verdict) << i;
    EXPECT_STREQ(v_.reason(), cases[i].reason) << i;
    (cases[i].verdict == ReferenceVerdict::kRange ? range : nan) += 1;
  }
  EXPECT_EQ(v_.counters().rejected_range, range);
  EXPECT_EQ(v_.counters().rejected_nan, nan);
  EXPECT_EQ(v_.counters().accepted, 0);
}

TEST_F(ReferenceValidatorTest, TheForceBoundIsTheConfiguredOne) {
  ReferenceLimits limits;
  limits.max_hand_force_n = 10.0;
  ReferenceValidator v(limits, kGapUs);
  reference_t r = Pushing(1, reference_t::HAND_FORCE_REGULATE);
  r.hand_force_n = 10.0;
  EXPECT_EQ(v.Check(r, 0), ReferenceVerdict::kAccepted);
  r.seq = 2;
  r.hand_force_n = 10.01;
  EXPECT_EQ(v.Check(r, 1'000), ReferenceVerdict::kRange);
}

TEST_F(ReferenceValidatorTest, EveryRejectionNamesItsReason) {
  reference_t r = Valid(1, 0);
  r.v_WG[0] = 5.0;
  EXPECT_EQ(v_.Check(r, 0), ReferenceVerdict::kRange);
  EXPECT_STREQ(v_.reason(), "v_WG");
  EXPECT_EQ(v_.Check(Valid(5, 0), 0), ReferenceVerdict::kAccepted);
  EXPECT_STREQ(v_.reason(), "");
  EXPECT_EQ(v_.Check(Valid(5, 0), 1'000), ReferenceVerdict::kSequence);
  EXPECT_STREQ(v_.reason(), "seq");
  r = Valid(6, 0);
  r.p_WE[0] += 0.5;
  EXPECT_EQ(v_.Check(r, 2'000), ReferenceVerdict::kRate);
  EXPECT_STREQ(v_.reason(), "p_WE");
}

TEST_F(ReferenceValidatorTest, CountsAddUp) {
  reference_t nan = Valid(1, 0);
  nan.a_WG[0] = std::nan("");
  v_.Check(nan, 0);
  v_.Check(Valid(1, 0), 0);
  v_.Check(Valid(1, 0), 0);
  const ReferenceCounters& c = v_.counters();
  EXPECT_EQ(c.accepted + c.rejected_decode + c.rejected_nan + c.rejected_range + c.rejected_rate +
                c.rejected_seq + c.rejected_resume,
            3);
}

}  // namespace
}  // namespace wbcd
