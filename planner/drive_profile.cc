#include "planner/drive_profile.h"

#include <cmath>

namespace wbcd::planner {

double DriveProfile::x(double t) const {
  const double tr = ramp_s();
  return t < tr ? 0.5 * accel_m_s2 * t * t : 0.5 * accel_m_s2 * tr * tr + speed_m_s * (t - tr);
}

double DriveProfile::TimeAt(double x_m) const {
  const double tr = ramp_s();
  const double x_ramp = 0.5 * accel_m_s2 * tr * tr;
  if (x_m <= x_ramp || speed_m_s <= 0.0) return std::sqrt(2.0 * x_m / accel_m_s2);
  return tr + (x_m - x_ramp) / speed_m_s;
}

}  // namespace wbcd::planner
