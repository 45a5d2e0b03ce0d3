#include "common/yaml_overrides.h"

#include "common/yaml_reader.h"
#include "wbc/errors.h"

namespace wbcd {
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

// The entry of a list a path part names: its index (`bumps.0.height_m`) or, in a list of maps,
// the one whose `name` is the part (`controller.tasks.posture.weight`: the task list's entries
// have unique names, and a name does not change when the stack is reordered). False if none.
bool FindListEntry(const YAML::Node& list, const std::string& part, YAML::Node* entry) {
  if (part.find_first_not_of("0123456789") == std::string::npos) {
    if (part.size() > 9) return false;  // no list is that long (and stoul cannot overflow)
    const std::size_t index = std::stoul(part);
    if (index >= list.size()) return false;
    entry->reset(list[index]);
    return true;
  }
  for (const YAML::Node& e : list) {
    if (e.IsMap() && e["name"] && e["name"].IsScalar() && e["name"].Scalar() == part) {
      entry->reset(e);
      return true;
    }
  }
  return false;
}

// Replaces the value of an existing key (the key node keeps its line for messages).
void ApplyOverride(YAML::Node root, const std::string& file, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  }
  if (eq + 1 == assignment.size()) throw ConfigError("--set " + assignment + ": empty value");
  const std::string key = assignment.substr(0, eq);
  const std::vector<std::string> parts = SplitDots(key);
  YAML::Node node = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    YAML::Node child;  // reset, never assigned: operator= would overwrite the tree
    bool found = false;
    if (!parts[i].empty() && node.IsMap() && node[parts[i]]) {
      child.reset(node[parts[i]]);
      found = true;
    } else if (!parts[i].empty() && node.IsSequence()) {
      found = FindListEntry(node, parts[i], &child);
    }
    if (!found) throw ConfigError("--set " + assignment + ": " + file + " has no key " + key);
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

void ApplyOverrides(YAML::Node root, const std::string& file,
                    const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) ApplyOverride(root, file, a);
}

YAML::Node LoadWithOverrides(const std::string& path, const std::vector<std::string>& assignments) {
  YamlReader probe = YamlReader::FromFile(path, nullptr);
  (void)probe;  // FromFile gives the file's error messages (missing file, syntax, not a map)
  YAML::Node root = YAML::LoadFile(path);
  ApplyOverrides(root, path, assignments);
  return root;
}

}  // namespace wbcd
