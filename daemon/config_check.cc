#include "daemon/config_check.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "daemon/backend_factory.h"
#include "daemon/config/can_map_loader.h"
#include "daemon/config/config.h"
#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/errors.h"

namespace wbcd {
namespace {

// "FILE:LINE" of the first line of `file` that holds `key:` (or `text` when !is_key) before a
// comment (the configuration's own keys are unique enough to point at where to look), or
// "FILE" when none does.
std::string WhereIs(const std::string& file, const std::string& text, bool is_key = true) {
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::size_t at = line.find(is_key ? text + ":" : text);
    const std::size_t hash = line.find('#');
    if (at != std::string::npos && (hash == std::string::npos || at < hash)) {
      return file + ":" + std::to_string(n);
    }
  }
  return file;
}

// The quadruped CoM height above flat ground [m] with the base level, the joints in the nominal
// posture and the lowest wheel touching the ground (as wbcd-model info computes it).
double StandingComHeight(const wbc::Model& model, const Config& config) {
  Eigen::VectorXd q = model.NeutralConfiguration();
  q.tail(model.num_joints()) = config.robot.nominal_posture;
  wbc::Workspace ws(model);
  const Eigen::Vector3d com_B =
      wbc::ComputeCenterOfMass(model, q, wbc::BodySubset::kQuadruped, &ws);
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 1; i < model.num_bodies(); ++i) {
    if (model.body(i).joint_type != wbc::JointType::kContinuous) continue;
    lowest = std::min(lowest, ws.X_WB[static_cast<std::size_t>(i)].translation().z());
  }
  const double base_height = std::isfinite(lowest) ? config.robot.wheel_radius_m - lowest : 0.0;
  return base_height + com_B.z();
}

class Checker {
 public:
  Checker(std::FILE* out, std::FILE* err) : out_(out), err_(err) {}
  // Runs `check`; prints "  NAME: ok (its summary)" or the error. Returns true when it passed.
  template <typename F>
  bool Item(const char* name, F check) {
    try {
      const std::string summary = check();
      std::fprintf(out_, "  %-17s ok (%s)\n", name, summary.c_str());
      return true;
    } catch (const std::exception& e) {
      // One error per line: an item may find several (every bus above its budget).
      const std::string what = e.what();
      const int n = 1 + static_cast<int>(std::count(what.begin(), what.end(), '\n'));
      std::fprintf(out_, "  %-17s FAILED (%d error%s)\n", name, n, n == 1 ? "" : "s");
      std::fprintf(err_, "%s\n", e.what());
      errors_ += n;
      return false;
    }
  }
  void Skip(const char* name, const char* why) {
    std::fprintf(out_, "  %-17s skipped (%s)\n", name, why);
  }
  int errors() const { return errors_; }

 private:
  std::FILE* out_;
  std::FILE* err_;
  int errors_ = 0;
};

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof(text), format, a, b, c);
  return text;
}

}  // namespace

int CheckConfiguration(const cli::SharedOptions& o, std::FILE* out, std::FILE* err) {
  Checker check(out, err);
  std::fprintf(out, "wbcd --check %s\n", o.config.c_str());
  Config config;
  const bool config_ok = check.Item("configuration", [&] {
    config = LoadConfig(o.config, nullptr, o.overrides);
    return std::string("backend ") + ToString(config.backend) +
           Format(", %.0f Hz, %.0f joints", 1.0 / config.control_period_s,
                  static_cast<double>(config.robot.joints.size())) +
           ", LCM " + config.lcm.url;
  });
  if (!config_ok) {
    for (const char* item : {"model", "reference limits", "real time", "CAN map", "world"}) {
      check.Skip(item, "no configuration");
    }
    std::fprintf(out, "wbcd --check: %d error(s)\n", check.errors());
    return check.errors();
  }
  std::optional<LoadedRobot> robot;
  const bool model_ok = check.Item("model", [&] {
    robot.emplace(LoadConfigAndModel(o.config, nullptr, o.overrides));
    const wbc::Model& m = robot->model;
    return config.robot.urdf_path + Format(": %.0f bodies, %.0f DOF, %.1f kg",
                                           static_cast<double>(m.num_bodies()),
                                           static_cast<double>(m.nv()), m.total_mass());
  });
  if (model_ok) {
    check.Item("reference limits", [&] {
      // A band that excludes the standing robot rejects every reference the planner sends
      // before the robot moves (docs/daemon.md, "Reference validation").
      const ReferenceLimits& l = config.safety.reference_limits;
      const double z = StandingComHeight(robot->model, config);
      if (z < l.com_z_min_m || z > l.com_z_max_m) {
        throw wbc::ConfigError(
            WhereIs(config.source, "com_z_min_m") +
            Format(": safety.reference_limits: the standing CoM height %.3f m is outside "
                   "[com_z_min_m, com_z_max_m] = [%.3f, %.3f] m",
                   z, l.com_z_min_m, l.com_z_max_m));
      }
      return Format("standing CoM height %.3f m in [%.2f, %.2f] m", z, l.com_z_min_m,
                    l.com_z_max_m);
    });
  } else {
    check.Skip("reference limits", "no model");
  }
  check.Item("real time", [&] {
    if (!config.realtime.enabled) return std::string("off");
    const long cpus = sysconf(_SC_NPROCESSORS_CONF);
    if (config.realtime.cpu >= cpus) {
      throw wbc::ConfigError(WhereIs(config.source, "cpu") + ": realtime.cpu: CPU " +
                             std::to_string(config.realtime.cpu) + " does not exist here (" +
                             std::to_string(cpus) + " CPUs)");
    }
    return "SCHED_FIFO " + std::to_string(config.realtime.priority) + ", CPU " +
           std::to_string(config.realtime.cpu) + " of " + std::to_string(cpus);
  });
  if (config.can_map_path.empty()) {  // the loader requires one with backend: can
    check.Skip("CAN map", "none in the configuration");
  } else {
    check.Item("CAN map", [&] {
      const hal::CanMap map = LoadCanMap(config.can_map_path, config.robot.joints, o.can_overrides);
      const std::vector<double> loads = BusLoads(map, config.control_period_s);
      // Every bus above the ceiling, each at its line of the map (the daemon's start-up,
      // CheckBusLoad, stops at the first; docs/can.md, "Bus load").
      std::string over;
      for (std::size_t b = 0; b < loads.size(); ++b) {
        if (loads[b] <= map.bus_load_ceiling) continue;
        const hal::CanBusConfig& bus = map.buses[b];
        over +=
            (over.empty() ? "" : "\n") + WhereIs(map.source, "name: " + bus.name, false) +
            ": bus '" + bus.name + "' (" + bus.interface + ")" +
            Format(": budgeted load %.0f %% at %.0f Hz is above bus_load_ceiling %.0f %%",
                   100.0 * loads[b], 1.0 / config.control_period_s, 100.0 * map.bus_load_ceiling) +
            " (move nodes to another bus, use CAN FD, or lower the rate)";
      }
      if (!over.empty()) throw wbc::ConfigError(over);
      CheckBusLoad(map, config.control_period_s);  // the daemon's own verdict, in case it differs
      std::size_t worst = 0;
      for (std::size_t b = 0; b < loads.size(); ++b) {
        if (loads[b] > loads[worst]) worst = b;
      }
      std::string s = config.can_map_path + Format(": %.0f buses, %.0f nodes",
                                                   static_cast<double>(map.buses.size()),
                                                   static_cast<double>(map.devices.size()));
      if (!loads.empty()) {
        s += Format(", highest load %.1f %% (ceiling %.0f %%)", 100.0 * loads[worst],
                    100.0 * map.bus_load_ceiling) +
             " on " + map.buses[worst].name;
      }
      return s;
    });
  }
  if (model_ok && (config.backend == BackendType::kSim || !o.sim_world.empty())) {
    // The sim backend's world: flat ground or --sim-world's scenario (its whole file is
    // validated, the mission part too); with backend: can a --sim-world is an error.
    check.Item("world", [&] {
      MakeBackend(config, robot->model, o.sim_world, o.can_overrides);
      return o.sim_world.empty() ? std::string("flat ground") : o.sim_world;
    });
  } else if (!model_ok) {
    check.Skip("world", "no model");
  }
  std::fprintf(out, "wbcd --check: %d error(s)\n", check.errors());
  return check.errors();
}

}  // namespace wbcd
