#pragma once
// Rounding, saturating conversions from a double to the integer types that travel in PDOs. Out of
// range values clamp to the type's limits (never wrap); NaN becomes 0 (the neutral value of every
// setpoint here: zero torque, zero velocity). noexcept and branch-only, for the tick.

#include <cmath>
#include <cstdint>
#include <limits>

namespace hal::devices {

/// round(x) clamped to [lo, hi]; NaN -> 0. T is an integer type of at most 32 bits.
template <typename T>
constexpr T SaturateRound(double x, T lo = std::numeric_limits<T>::min(),
                          T hi = std::numeric_limits<T>::max()) noexcept {
  static_assert(std::numeric_limits<T>::is_integer && sizeof(T) <= 4);
  if (!(x == x)) return T{0};  // NaN
  // Clamp before rounding: the double range is far wider than any 32-bit integer's.
  if (x <= static_cast<double>(lo)) return lo;
  if (x >= static_cast<double>(hi)) return hi;
  // Round half away from zero without std::lround (not constexpr in C++20).
  const double r = x >= 0.0 ? x + 0.5 : x - 0.5;
  const T v = static_cast<T>(r);  // truncation toward zero of r: in range by the clamps above
  if (v < lo) return lo;
  if (v > hi) return hi;
  return v;
}

/// round(x / lsb) saturated into T; sets *saturated when x / lsb is beyond T (or NaN), leaves it
/// alone otherwise (so one flag can collect a whole sample).
template <typename T>
T EncodeScaled(double x, double lsb, bool* saturated) noexcept {
  const double scaled = x / lsb;
  if (!(scaled >= static_cast<double>(std::numeric_limits<T>::min()) - 0.5 &&
        scaled <= static_cast<double>(std::numeric_limits<T>::max()) + 0.5)) {
    *saturated = true;
  }
  return SaturateRound<T>(scaled);
}

inline std::int16_t SaturateToInt16(double x) noexcept { return SaturateRound<std::int16_t>(x); }
inline std::int32_t SaturateToInt32(double x) noexcept { return SaturateRound<std::int32_t>(x); }
inline std::uint16_t SaturateToUint16(double x) noexcept { return SaturateRound<std::uint16_t>(x); }

}  // namespace hal::devices
