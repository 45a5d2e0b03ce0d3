#pragma once
// The hal::Backend that config `backend:` names, built (not configured) for the daemon.

#include <memory>
#include <string>

#include "daemon/config/config.h"
#include "hal/backend.h"
#include "wbc/model.h"

namespace wbcd {

/// `sim`: SimBackend with the robot standing in the nominal posture at the origin
/// (sim::StandingRobotParams), on flat ground or in the world of the wbcd-sim scenario file
/// `sim_world` (config/scenarios/*.yaml; its mission part is the planner's).
/// `can`: hal::CanBackend on the buses of the CAN map (config can_map, docs/can.md), after the
/// bus-load check at the control rate (a wbc::ConfigError names the bus and its load).
/// `can_map_overrides` ("key=value") apply to the CAN map file. Keeps `model`.
std::unique_ptr<hal::Backend> MakeBackend(const Config& config, const wbc::Model& model,
                                          const std::string& sim_world = "",
                                          const std::vector<std::string>& can_map_overrides = {});

}  // namespace wbcd
