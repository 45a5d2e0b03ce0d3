#include "daemon/reference_validator.h"

#include <algorithm>
#include <cmath>

namespace wbcd {
namespace {

// Largest |quaternion| - 1 accepted: a planner's normalized double quaternion is within 1e-15;
// 1e-3 still catches a wrong element order or an unnormalized sum.
constexpr double kQuaternionTolerance = 1e-3;
constexpr int kWheels = reference_t::NUM_WHEELS;
constexpr int kArmJoints = reference_t::NUM_ARM_JOINTS;
// A posture angle beyond this is a unit mistake (degrees), not a posture [rad].
constexpr double kMaxPostureRad = 2.0 * 3.141592653589793;

template <std::size_t N>
bool AllFinite(const double (&v)[N]) noexcept {
  return std::all_of(v, v + N, [](double x) { return std::isfinite(x); });
}

double Norm3(const double (&v)[3]) noexcept {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

double Distance3(const double (&a)[3], const double (&b)[3]) noexcept {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

bool UnitQuaternion(const double (&q)[4]) noexcept {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return std::abs(n - 1.0) <= kQuaternionTolerance;
}

bool Finite(const reference_t& r) noexcept {
  return AllFinite(r.p_WG) && AllFinite(r.v_WG) && AllFinite(r.a_WG) && AllFinite(r.w_G) &&
         AllFinite(r.quat_WB_xyzw) && AllFinite(r.w_WB_W) && AllFinite(r.q_wheel) &&
         AllFinite(r.qd_wheel) && AllFinite(r.qdd_wheel) && AllFinite(r.p_WE) &&
         AllFinite(r.v_WE) && AllFinite(r.a_WE) && AllFinite(r.quat_WE_xyzw) && AllFinite(r.w_WE) &&
         AllFinite(r.dw_WE) && AllFinite(r.suspension_x_B) && AllFinite(r.q_arm_posture);
}

bool InRange(const reference_t& r, const ReferenceLimits& l) noexcept {
  if (r.validity_us <= 0 || r.validity_us > l.max_validity_s * 1e6) return false;
  if (r.p_WG[2] < l.com_z_min_m || r.p_WG[2] > l.com_z_max_m) return false;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(r.p_WG[k]) > l.max_abs_xy_m || std::abs(r.p_WE[k]) > l.max_abs_xy_m) {
      return false;
    }
  }
  if (Norm3(r.v_WG) > l.max_speed_m_s || Norm3(r.v_WE) > l.max_speed_m_s) return false;
  if (Norm3(r.a_WG) > l.max_accel_m_s2 || Norm3(r.a_WE) > l.max_accel_m_s2) return false;
  if (Norm3(r.w_G) > l.max_angular_rate_rad_s || Norm3(r.w_WB_W) > l.max_angular_rate_rad_s ||
      Norm3(r.w_WE) > l.max_angular_rate_rad_s) {
    return false;
  }
  if (Norm3(r.dw_WE) > l.max_angular_accel_rad_s2) return false;
  if (!UnitQuaternion(r.quat_WB_xyzw) || !UnitQuaternion(r.quat_WE_xyzw)) return false;
  if (Distance3(r.p_WE, r.p_WG) > l.max_ee_distance_m) return false;
  for (int i = 0; i < kWheels; ++i) {
    if (r.wheel_mode[i] != reference_t::WHEEL_HOLD && r.wheel_mode[i] != reference_t::WHEEL_DRIVE) {
      return false;
    }
    if (std::abs(r.qd_wheel[i]) > l.max_wheel_rate_rad_s ||
        std::abs(r.qdd_wheel[i]) > l.max_wheel_accel_rad_s2 ||
        std::abs(r.suspension_x_B[i]) > l.max_suspension_x_m) {
      return false;
    }
  }
  if (r.use_arm_posture) {
    for (int i = 0; i < kArmJoints; ++i) {
      if (std::abs(r.q_arm_posture[i]) > kMaxPostureRad) return false;
    }
  }
  return true;
}

}  // namespace

const char* ToString(ReferenceVerdict verdict) noexcept {
  switch (verdict) {
    case ReferenceVerdict::kAccepted:
      return "accepted";
    case ReferenceVerdict::kDecode:
      return "decode";
    case ReferenceVerdict::kNan:
      return "nan";
    case ReferenceVerdict::kRange:
      return "range";
    case ReferenceVerdict::kSequence:
      return "sequence";
    case ReferenceVerdict::kRate:
      return "rate";
    case ReferenceVerdict::kResume:
      return "resume";
  }
  return "?";
}

ReferenceValidator::ReferenceValidator(const ReferenceLimits& limits, std::int64_t gap_timeout_us)
    : limits_(limits), gap_timeout_us_(gap_timeout_us) {}

ReferenceVerdict ReferenceValidator::CheckEncoded(const void* data, int size, std::int64_t now_us,
                                                  reference_t* out) noexcept {
  // decode() checks the fingerprint (a reference_t of another version, or another type on the
  // channel) and every length; it returns < 0 on any mismatch and never reads past `size`.
  // reference_t has no string or variable array: its decoder allocates nothing and cannot
  // throw, so this function can stay noexcept.
  if (data == nullptr || size <= 0 || out->decode(data, 0, size) < 0) {
    Count(ReferenceVerdict::kDecode);
    return ReferenceVerdict::kDecode;
  }
  return Check(*out, now_us);
}

void ReferenceValidator::SetMeasured(const double (&p_WG)[3], const double (&p_WE)[3],
                                     std::int64_t at_us) noexcept {
  std::copy(p_WG, p_WG + 3, measured_p_WG_);
  std::copy(p_WE, p_WE + 3, measured_p_WE_);
  measured_us_ = at_us;
  have_measured_ = true;
}

ReferenceVerdict ReferenceValidator::Classify(const reference_t& r,
                                              std::int64_t now_us) const noexcept {
  if (!Finite(r)) return ReferenceVerdict::kNan;
  if (!InRange(r, limits_)) return ReferenceVerdict::kRange;
  // Both times are this process's CLOCK_MONOTONIC: no overflow, no trust in the sender.
  const std::int64_t since_last_us = now_us - last_accepted_us_;
  const bool live = have_last_ && since_last_us >= 0 && since_last_us <= gap_timeout_us_;
  if (live) {
    if (r.seq <= last_seq_) return ReferenceVerdict::kSequence;
    // At least 1 ms: two references received in the same millisecond (a burst after a
    // scheduling delay) may still differ by the tolerance.
    const double dt_s = std::max(1e-3, static_cast<double>(since_last_us) * 1e-6);
    if (Distance3(r.p_WG, last_p_WG_) >
            limits_.max_com_rate_m_s * dt_s + limits_.jump_tolerance_m ||
        Distance3(r.p_WE, last_p_WE_) > limits_.max_ee_rate_m_s * dt_s + limits_.jump_tolerance_m) {
      return ReferenceVerdict::kRate;
    }
    return ReferenceVerdict::kAccepted;
  }
  // A new stream: it must start where the robot is.
  const std::int64_t measured_age_us = now_us - measured_us_;
  if (have_measured_ && measured_age_us >= 0 && measured_age_us <= gap_timeout_us_ &&
      (Distance3(r.p_WG, measured_p_WG_) > limits_.resume_tolerance_m ||
       Distance3(r.p_WE, measured_p_WE_) > limits_.resume_tolerance_m)) {
    return ReferenceVerdict::kResume;
  }
  return ReferenceVerdict::kAccepted;
}

ReferenceVerdict ReferenceValidator::Check(const reference_t& r, std::int64_t now_us) noexcept {
  const ReferenceVerdict verdict = Classify(r, now_us);
  Count(verdict);
  if (verdict == ReferenceVerdict::kAccepted) {
    have_last_ = true;
    last_seq_ = r.seq;
    last_accepted_us_ = now_us;
    std::copy(r.p_WG, r.p_WG + 3, last_p_WG_);
    std::copy(r.p_WE, r.p_WE + 3, last_p_WE_);
  }
  return verdict;
}

void ReferenceValidator::Count(ReferenceVerdict verdict) noexcept {
  switch (verdict) {
    case ReferenceVerdict::kAccepted:
      ++counters_.accepted;
      break;
    case ReferenceVerdict::kDecode:
      ++counters_.rejected_decode;
      break;
    case ReferenceVerdict::kNan:
      ++counters_.rejected_nan;
      break;
    case ReferenceVerdict::kRange:
      ++counters_.rejected_range;
      break;
    case ReferenceVerdict::kSequence:
      ++counters_.rejected_seq;
      break;
    case ReferenceVerdict::kRate:
      ++counters_.rejected_rate;
      break;
    case ReferenceVerdict::kResume:
      ++counters_.rejected_resume;
      break;
  }
}

}  // namespace wbcd
