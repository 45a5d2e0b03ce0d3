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
// Largest | |hand_force_axis_W| - 1 | accepted: the controller's own tolerance (it refuses a
// tick beyond it, docs/controller.md "Force-regulated hand contact", "Validation"), so that no
// accepted reference makes the controller damp.
constexpr double kHandForceAxisTolerance = 0.1;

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

// The first non-finite field's name, nullptr if every value is finite. The hand's force row
// counts whatever its mode: a NaN is a broken sender even where the mode says the value is not
// used (docs/daemon.md, "Reference validation").
const char* NonFinite(const reference_t& r) noexcept {
  if (!AllFinite(r.p_WG)) return "p_WG";
  if (!AllFinite(r.v_WG)) return "v_WG";
  if (!AllFinite(r.a_WG)) return "a_WG";
  if (!AllFinite(r.w_G)) return "w_G";
  if (!AllFinite(r.quat_WB_xyzw)) return "quat_WB_xyzw";
  if (!AllFinite(r.w_WB_W)) return "w_WB_W";
  if (!AllFinite(r.q_wheel)) return "q_wheel";
  if (!AllFinite(r.qd_wheel)) return "qd_wheel";
  if (!AllFinite(r.qdd_wheel)) return "qdd_wheel";
  if (!AllFinite(r.p_WE)) return "p_WE";
  if (!AllFinite(r.v_WE)) return "v_WE";
  if (!AllFinite(r.a_WE)) return "a_WE";
  if (!AllFinite(r.quat_WE_xyzw)) return "quat_WE_xyzw";
  if (!AllFinite(r.w_WE)) return "w_WE";
  if (!AllFinite(r.dw_WE)) return "dw_WE";
  if (!AllFinite(r.suspension_x_B)) return "suspension_x_B";
  if (!AllFinite(r.q_arm_posture)) return "q_arm_posture";
  if (!AllFinite(r.hand_force_axis_W)) return "hand_force_axis_W";
  if (!std::isfinite(r.hand_force_n)) return "hand_force_n";
  return nullptr;
}

// The hand's force row (docs/controller.md, "Force-regulated hand contact"): what is out of
// range, nullptr if nothing. Off (HAND_FORCE_NONE), the axis and the force are not used.
const char* HandForceOutOfRange(const reference_t& r, const ReferenceLimits& l) noexcept {
  if (r.hand_force_mode == reference_t::HAND_FORCE_NONE) return nullptr;
  if (r.hand_force_mode != reference_t::HAND_FORCE_REGULATE &&
      r.hand_force_mode != reference_t::HAND_FORCE_LIMIT) {
    return "hand_force_mode unknown";
  }
  if (std::abs(Norm3(r.hand_force_axis_W) - 1.0) > kHandForceAxisTolerance) {
    return "hand_force_axis_W not a unit vector";
  }
  if (r.hand_force_n < 0.0) return "hand_force_n negative";
  if (r.hand_force_n > l.max_hand_force_n) {
    return "hand_force_n above controller.hand_force.max_force_n";
  }
  return nullptr;
}

// The first bound of safety.reference_limits the reference is outside, nullptr if none.
const char* OutOfRange(const reference_t& r, const ReferenceLimits& l) noexcept {
  if (r.validity_us <= 0 || r.validity_us > l.max_validity_s * 1e6) return "validity_us";
  if (r.p_WG[2] < l.com_z_min_m || r.p_WG[2] > l.com_z_max_m) return "p_WG z";
  for (int k = 0; k < 2; ++k) {
    if (std::abs(r.p_WG[k]) > l.max_abs_xy_m) return "p_WG x y";
    if (std::abs(r.p_WE[k]) > l.max_abs_xy_m) return "p_WE x y";
  }
  if (Norm3(r.v_WG) > l.max_speed_m_s) return "v_WG";
  if (Norm3(r.v_WE) > l.max_speed_m_s) return "v_WE";
  if (Norm3(r.a_WG) > l.max_accel_m_s2) return "a_WG";
  if (Norm3(r.a_WE) > l.max_accel_m_s2) return "a_WE";
  if (Norm3(r.w_G) > l.max_angular_rate_rad_s) return "w_G";
  if (Norm3(r.w_WB_W) > l.max_angular_rate_rad_s) return "w_WB_W";
  if (Norm3(r.w_WE) > l.max_angular_rate_rad_s) return "w_WE";
  if (Norm3(r.dw_WE) > l.max_angular_accel_rad_s2) return "dw_WE";
  if (!UnitQuaternion(r.quat_WB_xyzw)) return "quat_WB_xyzw not unit";
  if (!UnitQuaternion(r.quat_WE_xyzw)) return "quat_WE_xyzw not unit";
  if (Distance3(r.p_WE, r.p_WG) > l.max_ee_distance_m) return "p_WE far from p_WG";
  for (int i = 0; i < kWheels; ++i) {
    if (r.wheel_mode[i] != reference_t::WHEEL_HOLD && r.wheel_mode[i] != reference_t::WHEEL_DRIVE) {
      return "wheel_mode unknown";
    }
    if (std::abs(r.qd_wheel[i]) > l.max_wheel_rate_rad_s) return "qd_wheel";
    if (std::abs(r.qdd_wheel[i]) > l.max_wheel_accel_rad_s2) return "qdd_wheel";
    if (std::abs(r.suspension_x_B[i]) > l.max_suspension_x_m) return "suspension_x_B";
  }
  if (r.use_arm_posture) {
    for (int i = 0; i < kArmJoints; ++i) {
      if (std::abs(r.q_arm_posture[i]) > kMaxPostureRad) return "q_arm_posture";
    }
  }
  return HandForceOutOfRange(r, l);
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
    reason_ = "";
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

ReferenceVerdict ReferenceValidator::Classify(const reference_t& r, std::int64_t now_us,
                                              const char** reason) const noexcept {
  *reason = "";
  if (const char* field = NonFinite(r)) {
    *reason = field;
    return ReferenceVerdict::kNan;
  }
  if (const char* bound = OutOfRange(r, limits_)) {
    *reason = bound;
    return ReferenceVerdict::kRange;
  }
  // Both times are this process's CLOCK_MONOTONIC: no overflow, no trust in the sender.
  const std::int64_t since_last_us = now_us - last_accepted_us_;
  const bool live = have_last_ && since_last_us >= 0 && since_last_us <= gap_timeout_us_;
  if (live) {
    if (r.seq <= last_seq_) {
      *reason = "seq";
      return ReferenceVerdict::kSequence;
    }
    // At least 1 ms: two references received in the same millisecond (a burst after a
    // scheduling delay) may still differ by the tolerance.
    const double dt_s = std::max(1e-3, static_cast<double>(since_last_us) * 1e-6);
    if (Distance3(r.p_WG, last_p_WG_) >
        limits_.max_com_rate_m_s * dt_s + limits_.jump_tolerance_m) {
      *reason = "p_WG";
      return ReferenceVerdict::kRate;
    }
    if (Distance3(r.p_WE, last_p_WE_) > limits_.max_ee_rate_m_s * dt_s + limits_.jump_tolerance_m) {
      *reason = "p_WE";
      return ReferenceVerdict::kRate;
    }
    return ReferenceVerdict::kAccepted;
  }
  // A new stream: it must start where the robot is.
  const std::int64_t measured_age_us = now_us - measured_us_;
  if (have_measured_ && measured_age_us >= 0 && measured_age_us <= gap_timeout_us_) {
    if (Distance3(r.p_WG, measured_p_WG_) > limits_.resume_tolerance_m) {
      *reason = "p_WG";
      return ReferenceVerdict::kResume;
    }
    if (Distance3(r.p_WE, measured_p_WE_) > limits_.resume_tolerance_m) {
      *reason = "p_WE";
      return ReferenceVerdict::kResume;
    }
  }
  return ReferenceVerdict::kAccepted;
}

ReferenceVerdict ReferenceValidator::Check(const reference_t& r, std::int64_t now_us) noexcept {
  const ReferenceVerdict verdict = Classify(r, now_us, &reason_);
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
