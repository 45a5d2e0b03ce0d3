#include "hal/devices/joint_scaling.h"

#include <cmath>

#include "hal/devices/saturate.h"

namespace hal::devices {

namespace {

bool PositiveFinite(double x) { return std::isfinite(x) && x > 0.0; }

// Clamps to +-limit; NaN passes through (SaturateRound maps it to 0).
double ClampSymmetric(double x, double limit) {
  if (x > limit) return limit;
  if (x < -limit) return -limit;
  return x;
}

}  // namespace

bool IsValid(const JointScaling& s) noexcept {
  return PositiveFinite(s.counts_per_rad) && (s.direction == 1 || s.direction == -1) &&
         std::isfinite(s.offset_rad) && PositiveFinite(s.rated_torque_nm) &&
         PositiveFinite(s.max_torque_nm) && PositiveFinite(s.nm_per_lsb);
}

double PositionFromCounts(const JointScaling& s, std::int32_t counts) noexcept {
  return s.direction * (static_cast<double>(counts) / s.counts_per_rad) + s.offset_rad;
}

std::int32_t CountsFromPosition(const JointScaling& s, double q_rad) noexcept {
  // Inverse of q = d * c / k + o with d = +-1: c = d * (q - o) * k.
  return SaturateToInt32(s.direction * (q_rad - s.offset_rad) * s.counts_per_rad);
}

double VelocityFromCounts(const JointScaling& s, std::int32_t counts_per_s) noexcept {
  return s.direction * (static_cast<double>(counts_per_s) / s.counts_per_rad);
}

std::int32_t CountsFromVelocity(const JointScaling& s, double qd_rad_s) noexcept {
  return SaturateToInt32(s.direction * qd_rad_s * s.counts_per_rad);
}

std::int16_t PermilleFromTorque(const JointScaling& s, double tau_nm) noexcept {
  const double tau_device = s.direction * ClampSymmetric(tau_nm, s.max_torque_nm);
  return SaturateToInt16(1000.0 * tau_device / s.rated_torque_nm);
}

double TorqueFromPermille(const JointScaling& s, std::int16_t permille) noexcept {
  return s.direction * (static_cast<double>(permille) * s.rated_torque_nm / 1000.0);
}

std::int16_t Int16FromTorque(const JointScaling& s, double tau_nm) noexcept {
  const double tau_device = s.direction * ClampSymmetric(tau_nm, s.max_torque_nm);
  return SaturateToInt16(tau_device / s.nm_per_lsb);
}

double TorqueFromInt16(const JointScaling& s, std::int16_t value) noexcept {
  return s.direction * (static_cast<double>(value) * s.nm_per_lsb);
}

}  // namespace hal::devices
