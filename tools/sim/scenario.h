#pragma once
// Scenario files of wbcd-sim (config/scenarios/*.yaml), read with the strict YamlReader: unknown
// keys, missing keys, wrong types and out-of-range values are errors naming file:line:key.
// `--set key.path=value` overrides are applied to the parsed YAML before it is read, so they go
// through the same validation; a --set key must already exist in the file.

#include <string>
#include <vector>

namespace wbcd::sim {

/// Only flat ground for now (bumps, door and wall are later work).
struct Scenario {
  std::string file;                     ///< the scenario file
  double duration_s = 0.0;              ///< simulated time [s]
  std::string controller_config;        ///< wbcd.yaml path, resolved against the scenario's folder
  double speed_m_s = 0.0;               ///< drive.speed_m_s: cruise speed along world x [m/s]
  double accel_m_s2 = 0.0;              ///< drive.accel_m_s2: ramp acceleration [m/s^2]
  double wheel_friction = 0.8;          ///< world.wheel_friction: Coulomb coefficient [-]
  double wheel_rolling_friction = 0.0;  ///< world.wheel_rolling_friction [m]
};

/// Loads `path` with the `overrides` ("a.b=value") applied. Throws wbc::ConfigError.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace wbcd::sim
