#pragma once
// Loader of the CAN map (config/can/*.yaml, schema in docs/can.md): strict like the main
// configuration (unknown keys, ranges, duplicates are errors naming file, line and key), and
// checked against the robot's joint list: every joint has exactly one node, there is one IMU and
// one base-position node, node ids are unique per bus.

#include <string>
#include <vector>

#include "hal/can_backend/can_map.h"

namespace wbcd {

/// Loads `path`. `joints` is config robot.joints (the model's joint order). `overrides`
/// ("a.b=value", yaml_overrides.h) are applied first. Throws wbc::ConfigError.
hal::CanMap LoadCanMap(const std::string& path, const std::vector<std::string>& joints,
                       const std::vector<std::string>& overrides = {});

/// Each bus's worst-case load at `period_s` (docs/can.md, "Bus load"), in map.buses order [0..].
std::vector<double> BusLoads(const hal::CanMap& map, double period_s);

/// Throws wbc::ConfigError naming the bus, its load and the ceiling if any bus is above
/// map.bus_load_ceiling at `period_s`.
void CheckBusLoad(const hal::CanMap& map, double period_s);

}  // namespace wbcd
