#pragma once
// The command-line options that wbcd and wbcd-rig share (they load the same configuration and
// the same CAN map, and build the same world): --config, --set, --set-can, --sim-world,
// --duration. Each program parses its own options and hands the rest to ParseSharedOption.

#include <string>
#include <vector>

namespace wbcd {

struct SharedOptions {
  std::string config;                      ///< --config FILE: config/wbcd.yaml or a copy
  std::vector<std::string> overrides;      ///< --set key=value: keys of the configuration
  std::vector<std::string> can_overrides;  ///< --set-can key=value: keys of the CAN map
  std::string sim_world;    ///< --sim-world SCENARIO.yaml: its world ("" = flat ground)
  double duration_s = 0.0;  ///< --duration S of wall time [s]; 0: until a signal
};

/// If argv[*i] is one of SharedOptions' options, stores it (and its value, advancing *i) and
/// returns true; otherwise returns false. Throws wbc::ConfigError for an option without its
/// value or a duration that is not a number of seconds > 0, naming the option and `usage`.
bool ParseSharedOption(int argc, char** argv, int* i, const char* usage, SharedOptions* out);

/// Throws wbc::ConfigError with `usage` when --config was not given.
void RequireConfig(const SharedOptions& options, const char* usage);

}  // namespace wbcd
