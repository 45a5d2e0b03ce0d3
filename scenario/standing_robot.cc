#include "scenario/standing_robot.h"

#include "scenario/scenario.h"
#include "wbc/dynamics/standing_posture.h"

namespace wbcd::sim {

SimBackendParams StandingRobotParams(const wbc::Model& model,
                                     const Eigen::VectorXd& nominal_posture, double period_s,
                                     double wheel_radius_m, const std::string& sim_world) {
  SimBackendParams p;
  p.initial_q = wbc::StandingConfiguration(model, nominal_posture, wheel_radius_m);
  p.world.time_step_s = period_s;
  p.world.wheel_radius_m = wheel_radius_m;
  if (!sim_world.empty()) {
    const Scenario scenario = LoadScenario(sim_world, {});
    ApplyWorld(scenario, &p.world);
    p.sensors = scenario.sensors;
    p.actuator_bandwidth_per_joint_hz = ActuatorBandwidths(scenario, model, p.world.wheel_joints);
  }
  return p;
}

}  // namespace wbcd::sim
