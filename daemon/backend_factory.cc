#include "daemon/backend_factory.h"

#include "sim_backend/scenario.h"
#include "sim_backend/sim_backend.h"
#include "wbc/errors.h"

namespace wbcd {

std::unique_ptr<hal::Backend> MakeBackend(const Config& config, const wbc::Model& model,
                                          const std::string& sim_world) {
  if (config.backend == BackendType::kCan) {
    throw wbc::ConfigError(config.source + ": backend: can is not built yet (issue 8); use sim");
  }
  sim::SimBackendParams p;
  p.initial_q = model.NeutralConfiguration();
  p.initial_q(2) = kStandingBaseHeightM;
  p.initial_q.tail(model.num_joints()) = config.robot.nominal_posture;
  p.world.time_step_s = config.control_period_s;
  p.world.wheel_radius_m = config.robot.wheel_radius_m;
  if (!sim_world.empty()) {
    const sim::Scenario scenario = sim::LoadScenario(sim_world, {});
    sim::ApplyWorld(scenario, &p.world);
    p.sensors = scenario.sensors;
    p.actuator_bandwidth_per_joint_hz =
        sim::ActuatorBandwidths(scenario, model, p.world.wheel_joints);
  }
  return std::make_unique<sim::SimBackend>(model, p);
}

}  // namespace wbcd
