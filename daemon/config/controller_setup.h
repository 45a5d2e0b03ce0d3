#pragma once
// The controller's setup from the configuration: the one place that maps `Config` onto
// wbc::ControllerSetup (the daemon's RT loop, wbcd-sim's closed loop, the tests and benchmarks
// all build their controller through it; docs/configuration.md).

#include "daemon/config/config.h"
#include "wbc/controller/controller.h"

namespace wbcd {

/// controller.*, robot.wheel_radius_m, robot.end_effector_frame, control_period_s and
/// safety.joint_damping_nms of `config`; no clock (the caller's: the daemon's monotonic clock, or
/// none in lockstep, docs/simulation.md "Determinism").
wbc::ControllerSetup ControllerSetupFrom(const Config& config);

}  // namespace wbcd
