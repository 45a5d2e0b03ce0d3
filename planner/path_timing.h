#pragma once
// What the plans share when their phases are placed along the path (docs/planner.md, "Phases
// placed along the path"): the refusal of a drive that never gets to the contact.

#include "planner/drive_profile.h"

namespace wbcd::planner {

/// Throws wbc::ConfigError naming `mission` ("door mission") and `contact_key` when `drive`
/// never reaches the place a drive at `times_at_speed_m_s` is at by `t_contact_s` (a drive
/// standing still: DriveProfile::SamePlaceTime infinite).
void RequireDriveReachesContact(const DriveProfile& drive, double times_at_speed_m_s,
                                const char* mission, const char* contact_key, double t_contact_s);

}  // namespace wbcd::planner
