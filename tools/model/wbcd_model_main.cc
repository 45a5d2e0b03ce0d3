// wbcd-model: inspect the robot model.
//   wbcd-model info URDF [--json] [--config YAML | --no-config] [--print-defaults]
//   wbcd-model dynamics URDF --state STATE.json [--json]
// Exit status (docs/tools.md): 0 on success, 1 on a bad file (one-line message on stderr), 2 on
// bad usage.

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "common/command_line.h"
#include "daemon/config/config.h"
#include "tools/model/dynamics_command.h"
#include "tools/model/model_info.h"
#include "wbc/errors.h"

namespace {

struct InfoArgs {
  std::string urdf;
  std::string config_path;
  bool json = false;
  bool no_config = false;
  bool print_defaults = false;
};

int RunInfo(InfoArgs a) {
  std::string& config_path = a.config_path;
  const std::string& urdf = a.urdf;
  if (a.no_config && !config_path.empty()) {
    throw wbcd::cli::UsageError("--config and --no-config exclude each other");
  }
  if (a.print_defaults && a.no_config) {
    throw wbcd::cli::UsageError("--print-defaults needs a configuration, not --no-config");
  }
  // The installed layout keeps wbcd.yaml beside the URDF (config/): use it unless told otherwise.
  if (config_path.empty() && !a.no_config) {
    const std::filesystem::path beside = std::filesystem::path(urdf).parent_path() / "wbcd.yaml";
    if (std::filesystem::exists(beside)) config_path = beside.string();
  }
  std::optional<wbcd::Config> config;
  std::vector<std::string> defaults;
  if (!config_path.empty()) config = wbcd::LoadConfig(config_path, &defaults);
  const std::string arm_root = config ? config->robot.arm_root_joint : std::string("arm_1");
  const wbc::Model model = wbc::Model::FromUrdfFile(urdf, arm_root);
  if (a.print_defaults) {
    if (!config) {
      throw wbcd::cli::UsageError("--print-defaults needs a configuration (no wbcd.yaml beside " +
                                  urdf + ": give --config)");
    }
    std::cerr << config_path << ": " << defaults.size() << " default(s) applied\n";
    for (const std::string& d : defaults) std::cerr << "  " << d << "\n";
  }
  std::optional<wbc::StandingPosture> standing;
  if (config) {
    wbcd::CheckAgainstModel(*config, model);
    standing = wbc::ComputeStandingPosture(model, config->robot.nominal_posture,
                                           config->robot.wheel_radius_m);
  }
  const wbc::StandingPosture* posture = standing ? &*standing : nullptr;
  if (a.json) {
    std::cout << wbcd::tools::ModelInfoJson(model, posture).dump(2) << "\n";
  } else {
    wbcd::tools::PrintModelInfo(model, posture, std::cout);
  }
  return 0;
}

int Run(int argc, char** argv) {
  wbcd::cli::CommandSet tool("wbcd-model",
                             "Inspects the robot model (docs/robot-model.md, "
                             "docs/dynamics.md).");
  InfoArgs info;
  wbcd::cli::CommandLine& i = tool.Add(
      "info", "URDF [--json] [--config YAML | --no-config] [--print-defaults]",
      "bodies, joints (type, axis, limits), DOF, masses, and the quadruped CoM in the nominal "
      "posture of the configuration");
  i.Positional("URDF", &info.urdf, "the robot's URDF (config/towrisir.urdf)");
  i.Flag("--json", &info.json, "print JSON instead of text");
  i.Text("--config", "YAML", &info.config_path,
         "the configuration whose nominal posture and arm root to use; default: wbcd.yaml beside "
         "the URDF when there is one");
  i.Flag("--no-config", &info.no_config, "use no configuration (the model alone)");
  i.Flag("--print-defaults", &info.print_defaults,
         "list on stderr the defaults the configuration loader applied");
  std::string urdf, state;
  bool json = false;
  wbcd::cli::CommandLine& d =
      tool.Add("dynamics", "URDF --state STATE.json [--json]",
               "M, C+G, G, wheel contact and end-effector Jacobians, quadruped CoM and JG of one "
               "state (docs/dynamics.md: state file format)");
  d.Positional("URDF", &urdf, "the robot's URDF (config/towrisir.urdf)");
  d.Text("--state", "STATE.json", &state,
         "the state: base pose and twist, joint positions and "
         "velocities (docs/dynamics.md)");
  d.Require("--state");
  d.Flag("--json", &json, "print JSON instead of text");
  tool.Epilog(
      "exit status: 0 on success; 1 for a bad file (one line on stderr); 2 for a bad "
      "command line.");
  std::string command;
  if (tool.Parse(argc, argv, &command) != wbcd::cli::Outcome::kRun) return 0;
  if (command == "info") return RunInfo(info);
  return wbcd::tools::RunDynamicsCommand(urdf, state, json);
}

}  // namespace

int main(int argc, char** argv) {
  return wbcd::cli::Main("wbcd-model", [&] { return Run(argc, argv); });
}
