#include "planner/path_timing.h"

#include <cmath>
#include <cstdio>

#include "wbc/errors.h"

namespace wbcd::planner {

void RequireDriveReachesContact(const DriveProfile& drive, double times_at_speed_m_s,
                                const char* mission, const char* contact_key, double t_contact_s) {
  if (std::isfinite(drive.SamePlaceTime(times_at_speed_m_s, t_contact_s))) return;
  char text[320];
  std::snprintf(text, sizeof text,
                "%s: the drive (speed_m_s %.2f m/s) never reaches the place of the contact "
                "(%.2f m along the path, %s %.2f s at times_at_speed_m_s %.2f m/s): needs "
                "speed_m_s > 0",
                mission, drive.speed_m_s,
                DriveProfile{times_at_speed_m_s, drive.accel_m_s2}.x(t_contact_s), contact_key,
                t_contact_s, times_at_speed_m_s);
  throw wbc::ConfigError(text);
}

}  // namespace wbcd::planner
