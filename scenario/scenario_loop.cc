#include "scenario/scenario_loop.h"

#include "wbc/dynamics/standing_posture.h"

namespace wbcd::sim {

ClosedLoopSetup ScenarioLoopSetup(const Scenario& scenario, const wbc::Model& model,
                                  const wbc::ControllerSetup& controller,
                                  const Eigen::VectorXd& nominal_posture, double wheel_radius_m,
                                  double control_period_s) {
  ClosedLoopSetup setup;
  setup.controller = controller;
  setup.nominal_posture = nominal_posture;
  setup.backend.initial_q = wbc::StandingConfiguration(model, nominal_posture, wheel_radius_m);
  SimWorldParams& world = setup.backend.world;
  world.time_step_s = control_period_s;
  world.wheel_radius_m = wheel_radius_m;
  ApplyWorld(scenario, &world);
  setup.backend.sensors = scenario.sensors;
  setup.backend.actuator_bandwidth_per_joint_hz =
      ActuatorBandwidths(scenario, model, world.wheel_joints);
  setup.drive = scenario.drive;
  setup.planner_period_s = scenario.planner_period_s;
  setup.extrapolate_reference = scenario.extrapolate_reference;
  setup.arm_plan = [&scenario](const planner::Path& path, const planner::Pose& ee0) {
    return MakeArmPlan(scenario, path, ee0);
  };
  // An unreachable plan is refused before the first tick unless the scenario runs one on purpose
  // (reach_check: false, docs/simulation.md).
  setup.reach_check_s = scenario.reach_check ? scenario.duration_s : 0.0;
  // Lockstep runs read no host clock (deterministic); a real-time run is timed like the daemon.
  setup.host_timing = scenario.realtime;
  setup.hand_force_sensor = scenario.ee_force_sensor;
  return setup;
}

}  // namespace wbcd::sim
