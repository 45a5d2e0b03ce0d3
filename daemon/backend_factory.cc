#include "daemon/backend_factory.h"

#include <cstdio>

#include "daemon/config/can_map_loader.h"
#include "hal/can_backend/can_backend.h"
#include "scenario/standing_robot.h"
#include "sim_backend/sim_backend.h"
#include "wbc/errors.h"

namespace wbcd {

std::unique_ptr<hal::Backend> MakeBackend(const Config& config, const wbc::Model& model,
                                          const std::string& sim_world,
                                          const std::vector<std::string>& can_map_overrides) {
  if (config.backend == BackendType::kCan) {
    if (!sim_world.empty()) {
      throw wbc::ConfigError(
          "--sim-world is for backend: sim; with backend: can the world is "
          "wbcd-rig's (docs/can.md)");
    }
    hal::CanBackendOptions o;
    o.map = LoadCanMap(config.can_map_path, config.robot.joints, can_map_overrides);
    CheckBusLoad(o.map, config.control_period_s);
    o.bus_loads = BusLoads(o.map, config.control_period_s);
    for (std::size_t b = 0; b < o.map.buses.size(); ++b) {
      std::fprintf(stderr, "wbcd: CAN bus %s (%s): budgeted load %.1f %% at %.0f Hz\n",
                   o.map.buses[b].name.c_str(), o.map.buses[b].interface.c_str(),
                   100.0 * o.bus_loads[b], 1.0 / config.control_period_s);
    }
    o.num_joints = model.num_joints();
    const Eigen::VectorXd effort = model.JointEffortLimits();
    o.max_torque_nm.assign(effort.data(), effort.data() + effort.size());
    return std::make_unique<hal::CanBackend>(std::move(o));
  }
  return std::make_unique<sim::SimBackend>(
      model, sim::StandingRobotParams(model, config.robot.nominal_posture, config.control_period_s,
                                      config.robot.wheel_radius_m, sim_world));
}

}  // namespace wbcd
