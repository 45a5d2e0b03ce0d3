#pragma once
// ReferenceValidator: the daemon's gate for reference_t (issue 7, deliverable 3). Runs on the
// LCM thread, before anything reaches the RT thread's mailbox. A reference is rejected and
// counted, by the first check it fails, when it
//   - does not decode (wrong fingerprint, truncated, garbage): kDecode;
//   - holds a NaN or an infinity anywhere: kNan;
//   - has a value outside config safety.reference_limits (CoM height band, speeds,
//     accelerations, angular rates, wheel rates, end-effector distance from the CoM, a
//     non-unit quaternion, an unknown wheel mode, a validity horizon <= 0 or too long): kRange;
//   - does not increase the sequence number over the last accepted one (a replay, a stale
//     duplicate, a planner restarted with a smaller seq): kSequence;
//   - jumps from the last accepted reference further than the rate limits allow over the
//     utime difference (CoM and end-effector position): kRate. Only against a reference accepted
//     within safety.reference_timeout_s: after a gap the next one is judged on its own (the RT
//     thread holds meanwhile, so there is no trajectory left to jump from).
// Not thread-safe: one LCM thread owns it. Allocation-free.

#include <cstdint>

#include <wbcd/reference_t.hpp>

#include "daemon/config/reference_limits.h"

namespace wbcd {

enum class ReferenceVerdict : std::uint8_t { kAccepted, kDecode, kNan, kRange, kSequence, kRate };

const char* ToString(ReferenceVerdict verdict) noexcept;

struct ReferenceCounters {
  std::int64_t accepted = 0;
  std::int64_t rejected_decode = 0;
  std::int64_t rejected_nan = 0;
  std::int64_t rejected_range = 0;
  std::int64_t rejected_rate = 0;
  std::int64_t rejected_seq = 0;
};

class ReferenceValidator {
 public:
  /// \param limits          the bounds and rate limits (safety.reference_limits)
  /// \param gap_timeout_us  a previous reference older than this is no base for the rate check
  ///                        (safety.reference_timeout_s) [us]
  ReferenceValidator(const ReferenceLimits& limits, std::int64_t gap_timeout_us);

  /// Decodes `size` bytes (an LCM message body) into `*out` and checks it. `now_us` is the
  /// receiver's CLOCK_MONOTONIC [us].
  ReferenceVerdict CheckEncoded(const void* data, int size, std::int64_t now_us,
                                reference_t* out) noexcept;
  /// Checks a decoded reference. Counts the verdict; an accepted one becomes the base of the
  /// next sequence and rate checks.
  ReferenceVerdict Check(const reference_t& ref, std::int64_t now_us) noexcept;

  const ReferenceCounters& counters() const noexcept { return counters_; }
  /// The limits (for messages).
  const ReferenceLimits& limits() const noexcept { return limits_; }

 private:
  ReferenceVerdict Classify(const reference_t& ref, std::int64_t now_us) const noexcept;
  void Count(ReferenceVerdict verdict) noexcept;

  ReferenceLimits limits_;
  std::int64_t gap_timeout_us_;
  ReferenceCounters counters_;
  bool have_last_ = false;
  std::int64_t last_seq_ = 0;
  std::int64_t last_accepted_us_ = 0;
  std::int64_t last_utime_ = 0;
  double last_p_WG_[3] = {0.0, 0.0, 0.0};
  double last_p_WE_[3] = {0.0, 0.0, 0.0};
};

}  // namespace wbcd
