#include "tools/sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <memory>

#include "daemon/config/yaml_reader.h"
#include "wbc/errors.h"

namespace wbcd::sim {
namespace {

using wbc::ConfigError;

std::vector<std::string> SplitDots(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

// Replaces the value of an existing key (the key node keeps its line for messages).
void ApplyOverride(YAML::Node root, const std::string& path, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  }
  if (eq + 1 == assignment.size()) throw ConfigError("--set " + assignment + ": empty value");
  const std::string key = assignment.substr(0, eq);
  const std::vector<std::string> parts = SplitDots(key);
  YAML::Node node = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].empty() || !node.IsMap() || !node[parts[i]]) {
      throw ConfigError("--set " + assignment + ": " + path + " has no key " + key);
    }
    YAML::Node child = node[parts[i]];
    if (i + 1 == parts.size()) {
      if (child.IsMap() || child.IsSequence()) {
        throw ConfigError("--set " + assignment + ": " + key + " is not a scalar");
      }
      YAML::Node value;
      try {
        value = YAML::Load(assignment.substr(eq + 1));
      } catch (const YAML::Exception& e) {
        throw ConfigError("--set " + assignment + ": bad value: " + e.msg);
      }
      child = value;  // yaml-cpp: writes through to the entry of `node`
    }
    node.reset(child);  // rebinds (operator= would overwrite the tree)
  }
}

}  // namespace

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  YamlReader probe = YamlReader::FromFile(path, nullptr);
  (void)probe;  // FromFile gives the file's error messages (missing file, syntax)
  YAML::Node root = YAML::LoadFile(path);
  if (!root.IsMap()) throw ConfigError(path + ": the scenario must be a mapping");
  for (const std::string& o : overrides) ApplyOverride(root, path, o);

  YamlReader r(root, path, "", nullptr);
  Scenario s;
  s.file = path;
  s.duration_s = r.RequiredDouble("duration_s", 0.001, 3600.0);
  const std::string cfg = r.RequiredString("controller_config");
  const std::filesystem::path cfg_path(cfg);
  s.controller_config = cfg_path.is_absolute()
                            ? cfg
                            : (std::filesystem::path(path).parent_path() / cfg_path).string();
  YamlReader drive = r.RequiredMap("drive");
  s.speed_m_s = drive.RequiredDouble("speed_m_s", 0.0, 3.0);
  s.accel_m_s2 = drive.RequiredDouble("accel_m_s2", 0.01, 5.0);
  drive.Finish();
  YamlReader world = r.RequiredMap("world");
  world.RequiredChoice("ground", {"flat"});
  s.wheel_friction = world.RequiredDouble("wheel_friction", 0.0, 2.0);
  s.wheel_rolling_friction = world.RequiredDouble("wheel_rolling_friction", 0.0, 0.1);
  world.Finish();
  r.Finish();
  return s;
}

}  // namespace wbcd::sim
