#pragma once
// The hal::Backend that config `backend:` names, built (not configured) for the daemon.

#include <memory>
#include <string>

#include "daemon/config/config.h"
#include "hal/backend.h"
#include "wbc/model.h"

namespace wbcd {

/// docs/robot-model.md: base height with the nominal posture and the wheels on the ground [m].
inline constexpr double kStandingBaseHeightM = 0.5785;

/// `sim`: SimBackend with the robot standing in the nominal posture at the origin, one physics
/// step per control period, on flat ground with ideal sensors and actuators, or in the world
/// (bumps, door, wall, friction), sensors and actuators of the wbcd-sim scenario file
/// `sim_world` (config/scenarios/*.yaml; its mission part is the planner's). `can`: a
/// wbc::ConfigError (issue 8). Keeps `model`.
std::unique_ptr<hal::Backend> MakeBackend(const Config& config, const wbc::Model& model,
                                          const std::string& sim_world = "");

}  // namespace wbcd
