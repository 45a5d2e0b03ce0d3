#include "planner/drive_profile.h"

#include <cmath>
#include <limits>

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

double DriveProfile::SamePlaceTime(double reference_speed_m_s, double t_reference_s) const {
  // The same drive: the boundary exactly as written (no round trip through x).
  if (reference_speed_m_s == speed_m_s) return t_reference_s;
  const DriveProfile reference{reference_speed_m_s, accel_m_s2};
  const double x_m = reference.x(t_reference_s);
  if (speed_m_s <= 0.0 && x_m > 0.0) return std::numeric_limits<double>::infinity();
  return TimeAt(x_m);
}

}  // namespace wbcd::planner
