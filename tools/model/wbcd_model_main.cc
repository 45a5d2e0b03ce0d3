// wbcd-model: inspect the robot model.
//   wbcd-model info URDF [--json] [--config YAML]
// Exit status: 0 on success, 1 on a bad file (one-line message on stderr), 2 on bad usage.

#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "daemon/config/config.h"
#include "tools/model/dynamics_command.h"
#include "tools/model/model_info.h"
#include "wbc/errors.h"

namespace {

constexpr const char* kUsage =
    "usage: wbcd-model info URDF [--json] [--config YAML | --no-config] [--print-defaults]\n"
    "       wbcd-model dynamics URDF --state STATE.json [--json]\n"
    "  info     bodies, joints (type, axis, limits), DOF, masses, and the quadruped CoM in the\n"
    "           nominal posture of the configuration (--config, or wbcd.yaml beside the URDF);\n"
    "           --print-defaults lists the defaults the configuration loader applied\n"
    "  dynamics M, C+G, G, wheel contact and end-effector Jacobians, quadruped CoM and JG of\n"
    "           one state (docs/dynamics.md: state file format)\n";

int RunInfo(const std::vector<std::string>& args) {
  std::string urdf;
  std::string config_path;
  bool json = false;
  bool no_config = false;
  bool print_defaults = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") {
      json = true;
    } else if (args[i] == "--no-config") {
      no_config = true;
    } else if (args[i] == "--print-defaults") {
      print_defaults = true;
    } else if (args[i] == "--config" && i + 1 < args.size()) {
      config_path = args[++i];
    } else if (!args[i].empty() && args[i][0] != '-' && urdf.empty()) {
      urdf = args[i];
    } else {
      std::cerr << "wbcd-model info: unexpected argument '" << args[i] << "'\n" << kUsage;
      return 2;
    }
  }
  if (urdf.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  // The installed layout keeps wbcd.yaml beside the URDF (config/): use it unless told otherwise.
  if (config_path.empty() && !no_config) {
    const std::filesystem::path beside = std::filesystem::path(urdf).parent_path() / "wbcd.yaml";
    if (std::filesystem::exists(beside)) config_path = beside.string();
  }
  std::optional<wbcd::Config> config;
  std::vector<std::string> defaults;
  if (!config_path.empty()) config = wbcd::LoadConfig(config_path, &defaults);
  const std::string arm_root = config ? config->robot.arm_root_joint : std::string("arm_1");
  const wbc::Model model = wbc::Model::FromUrdfFile(urdf, arm_root);
  if (print_defaults) {
    if (!config) {
      std::cerr << "wbcd-model info: --print-defaults needs a configuration\n";
      return 2;
    }
    std::cerr << config_path << ": " << defaults.size() << " default(s) applied\n";
    for (const std::string& d : defaults) std::cerr << "  " << d << "\n";
  }
  std::optional<wbcd::tools::StandingPosture> standing;
  if (config) {
    wbcd::CheckAgainstModel(*config, model);
    standing = wbcd::tools::ComputeStandingPosture(model, config->robot.nominal_posture,
                                                   config->robot.wheel_radius_m);
  }
  const wbcd::tools::StandingPosture* posture = standing ? &*standing : nullptr;
  if (json) {
    std::cout << wbcd::tools::ModelInfoJson(model, posture).dump(2) << "\n";
  } else {
    wbcd::tools::PrintModelInfo(model, posture, std::cout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::cerr << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (command == "info") return RunInfo(args);
    if (command == "dynamics") return wbcd::tools::RunDynamicsCommand(args);
    std::cerr << "wbcd-model: unknown command '" << command << "'\n" << kUsage;
    return 2;
  } catch (const wbc::ConfigError& e) {
    std::cerr << "wbcd-model: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "wbcd-model: error: " << e.what() << "\n";
    return 1;
  }
}
