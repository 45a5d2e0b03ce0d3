#pragma once
// The closed loop of a scenario file as wbcd-sim runs it (docs/simulation.md, "wbcd-sim"): the one
// place that turns a Scenario into a ClosedLoopSetup, for the tool and the tests that replay its
// ticks.

#include <Eigen/Core>

#include "scenario/closed_loop.h"
#include "scenario/scenario.h"
#include "wbc/controller/controller.h"
#include "wbc/model.h"

namespace wbcd::sim {

/// The scenario's loop: `controller` (from the robot's configuration), the nominal standing
/// start, the world with its time step `control_period_s`, the sensors, the actuators, the drive,
/// the arm's plan and the reach check (refused plans throw when the loop is built). `scenario`
/// must outlive the setup: the arm's plan reads it.
ClosedLoopSetup ScenarioLoopSetup(const Scenario& scenario, const wbc::Model& model,
                                  const wbc::ControllerSetup& controller,
                                  const Eigen::VectorXd& nominal_posture, double wheel_radius_m,
                                  double control_period_s);

}  // namespace wbcd::sim
