#pragma once
// ReferenceValidator: the daemon's gate for reference_t (docs/daemon.md, "Reference
// validation"). Runs on the LCM thread, before anything reaches the RT thread's mailbox. A
// reference is rejected and counted, by the first check it fails, when it
//   - does not decode (wrong fingerprint, truncated, garbage): kDecode;
//   - holds a NaN or an infinity anywhere: kNan;
//   - has a value outside config safety.reference_limits (CoM height band, speeds,
//     accelerations, angular rates, wheel rates, end-effector distance from the CoM, a
//     non-unit quaternion, an unknown wheel mode, a validity horizon <= 0 or too long), or a
//     hand force row that is on with an unknown mode, an axis not unit within 0.1, or a force
//     below 0 or above controller.hand_force.max_force_n: kRange;
//   - continues a live stream (the last acceptance within safety.reference_timeout_s) and
//     does not increase its sequence number (a replay, a stale duplicate): kSequence;
//   - continues a live stream and jumps from the last accepted reference further than the
//     rate limits allow over the time between their receipts (CoM and end-effector position):
//     kRate. The time is the daemon's own receive clock (CLOCK_MONOTONIC), never the sender's
//     utime, and at most the stream timeout: a sender can neither buy a larger jump with a
//     future utime nor overflow the arithmetic with an extreme one;
//   - starts a stream (the first reference, or the first after a gap) further than
//     reference_limits.resume_tolerance_m from the measured CoM or hand (SetMeasured, from the
//     RT thread's snapshots): kResume. A stream resumes where the robot is, never with a jump.
// After a gap the sequence number is forgotten: a new planner run, or one that was stopped,
// starts afresh, and no single message (seq = INT64_MAX) can lock the planner out for longer
// than the stream timeout.
// Not thread-safe: one LCM thread owns it. Allocation-free.

#include <cstdint>

#include <wbcd/reference_t.hpp>

#include "daemon/config/reference_limits.h"

namespace wbcd {

enum class ReferenceVerdict : std::uint8_t {
  kAccepted,
  kDecode,
  kNan,
  kRange,
  kSequence,
  kRate,
  kResume
};

const char* ToString(ReferenceVerdict verdict) noexcept;

struct ReferenceCounters {
  std::int64_t accepted = 0;
  std::int64_t rejected_decode = 0;
  std::int64_t rejected_nan = 0;
  std::int64_t rejected_range = 0;
  std::int64_t rejected_rate = 0;
  std::int64_t rejected_seq = 0;
  std::int64_t rejected_resume = 0;
};

class ReferenceValidator {
 public:
  /// \param limits          the bounds and rate limits (safety.reference_limits)
  /// \param gap_timeout_us  a previous reference accepted longer ago than this ends the stream:
  ///                        the next one starts a new one (safety.reference_timeout_s) [us]
  ReferenceValidator(const ReferenceLimits& limits, std::int64_t gap_timeout_us);

  /// Decodes `size` bytes (an LCM message body) into `*out` and checks it. `now_us` is the
  /// receiver's CLOCK_MONOTONIC [us].
  ReferenceVerdict CheckEncoded(const void* data, int size, std::int64_t now_us,
                                reference_t* out) noexcept;
  /// Checks a decoded reference. Counts the verdict; an accepted one becomes the base of the
  /// next sequence and rate checks.
  ReferenceVerdict Check(const reference_t& ref, std::int64_t now_us) noexcept;

  /// The measured quadruped CoM and hand position (W) [m] at `at_us` (CLOCK_MONOTONIC) [us]:
  /// the base of the resume check. Without a measurement within the stream timeout, a stream
  /// starts unchecked against the robot (the RT thread's governor still limits it).
  void SetMeasured(const double (&p_WG)[3], const double (&p_WE)[3], std::int64_t at_us) noexcept;

  const ReferenceCounters& counters() const noexcept { return counters_; }
  /// What the last Check rejected, naming the field ("hand_force_axis_W not a unit vector",
  /// "p_WG"): a static string, "" for an acceptance or a decode failure. For the journal.
  const char* reason() const noexcept { return reason_; }
  /// The limits (for messages).
  const ReferenceLimits& limits() const noexcept { return limits_; }

 private:
  ReferenceVerdict Classify(const reference_t& ref, std::int64_t now_us,
                            const char** reason) const noexcept;
  void Count(ReferenceVerdict verdict) noexcept;

  ReferenceLimits limits_;
  std::int64_t gap_timeout_us_;
  ReferenceCounters counters_;
  const char* reason_ = "";
  bool have_last_ = false;
  std::int64_t last_seq_ = 0;
  std::int64_t last_accepted_us_ = 0;
  double last_p_WG_[3] = {0.0, 0.0, 0.0};
  double last_p_WE_[3] = {0.0, 0.0, 0.0};
  bool have_measured_ = false;
  std::int64_t measured_us_ = 0;
  double measured_p_WG_[3] = {0.0, 0.0, 0.0};
  double measured_p_WE_[3] = {0.0, 0.0, 0.0};
};

}  // namespace wbcd
