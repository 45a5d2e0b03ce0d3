#pragma once
// The minimum-jerk blend s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on tau in [0, 1] (Flash and
// Hogan 1985): zero velocity and acceleration at both ends, so every phase of a mission starts
// and ends without a jump in the reference acceleration.

#include <algorithm>

namespace wbcd::planner {

/// s(tau) for tau clamped to [0, 1]: 0 before, 1 after.
inline double MinJerk(double tau) {
  const double x = std::clamp(tau, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

/// s on [t0, t0 + duration] at time t [s].
inline double MinJerkAt(double t, double t0, double duration) {
  return MinJerk((t - t0) / duration);
}

}  // namespace wbcd::planner
