#include "common/yaml_overrides.h"

#include <cctype>

#include "common/yaml_reader.h"
#include "wbc/errors.h"

namespace wbcd {
namespace {

using wbc::ConfigError;

// One dotted part of a key path: a map key and the list indices after it ("bumps[1]").
struct PathPart {
  std::string key;
  std::vector<std::size_t> indices;
};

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

std::vector<PathPart> ParsePath(const std::string& assignment, const std::string& key) {
  std::vector<PathPart> path;
  for (const std::string& text : SplitDots(key)) {
    PathPart part;
    const std::size_t bracket = text.find('[');
    part.key = text.substr(0, bracket);
    if (part.key.empty()) throw ConfigError("--set " + assignment + ": empty key in " + key);
    std::size_t pos = bracket;
    while (pos != std::string::npos && pos < text.size()) {
      const std::size_t close = text.find(']', pos);
      const std::string digits =
          close == std::string::npos ? "" : text.substr(pos + 1, close - pos - 1);
      bool ok = text[pos] == '[' && !digits.empty() && digits.size() <= 6;
      for (char c : digits) ok = ok && std::isdigit(static_cast<unsigned char>(c)) != 0;
      if (!ok) {
        throw ConfigError("--set " + assignment + ": bad list index in '" + text +
                          "' (expected key[N], N >= 0)");
      }
      part.indices.push_back(static_cast<std::size_t>(std::stoul(digits)));
      pos = close + 1;
    }
    path.push_back(part);
  }
  return path;
}

// The entry of a list of maps whose `name` is `name` (`controller.tasks.posture.weight`: the task
// list's entries have unique names, and a name does not change when the stack is reordered).
bool FindNamedEntry(const YAML::Node& list, const std::string& name, YAML::Node* entry) {
  for (const YAML::Node& e : list) {
    if (e.IsMap() && e["name"] && e["name"].IsScalar() && e["name"].Scalar() == name) {
      entry->reset(e);
      return true;
    }
  }
  return false;
}

// The node a missing entry becomes: a list when indexed next, a map when a key follows, else a
// placeholder the value replaces.
YAML::Node NewNode(bool list_next, bool last) {
  if (list_next) return YAML::Node(YAML::NodeType::Sequence);
  return last ? YAML::Node() : YAML::Node(YAML::NodeType::Map);
}

// Replaces (or, with create_missing, creates) the value at the key path. Existing key nodes keep
// their line for messages.
void ApplyOverride(YAML::Node root, const std::string& file, const std::string& assignment,
                   bool create_missing) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  }
  if (eq + 1 == assignment.size()) throw ConfigError("--set " + assignment + ": empty value");
  const std::string key = assignment.substr(0, eq);
  const std::vector<PathPart> parts = ParsePath(assignment, key);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + assignment + ": bad value: " + e.msg);
  }
  const std::string prefix = "--set " + assignment + ": ";
  YAML::Node node = root;
  std::string where;  // the path walked so far, for messages
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const PathPart& part = parts[i];
    const bool last = i + 1 == parts.size();
    YAML::Node child;  // reset, never assigned: operator= would overwrite the tree
    if (node.IsSequence()) {
      // A list of maps entered by a dotted part: the entry of that name.
      if (!FindNamedEntry(node, part.key, &child)) {
        throw ConfigError(prefix + file + ": " + where + " has no entry named '" + part.key +
                          "' (a list entry is key[N] or, in a list of named maps, key.name)");
      }
      where += "." + part.key;
    } else {
      if (!node.IsMap()) throw ConfigError(prefix + file + ": " + where + " is not a mapping");
      where += (where.empty() ? "" : ".") + part.key;
      if (!node[part.key]) {
        if (!create_missing) throw ConfigError(prefix + file + " has no key " + where);
        node[part.key] = NewNode(!part.indices.empty(), last);
      }
      child.reset(node[part.key]);
    }
    for (std::size_t k = 0; k < part.indices.size(); ++k) {
      const std::size_t index = part.indices[k];
      if (!child.IsSequence()) throw ConfigError(prefix + file + ": " + where + " is not a list");
      const std::size_t size = child.size();
      if (index == size && create_missing) {
        child.push_back(NewNode(k + 1 < part.indices.size(), last && k + 1 == part.indices.size()));
      } else if (index >= size) {
        throw ConfigError(prefix + file + ": " + where + " has " + std::to_string(size) +
                          " entries (no [" + std::to_string(index) + "]" +
                          (create_missing ? "; [" + std::to_string(size) + "] appends one)" : ")"));
      }
      where += "[" + std::to_string(index) + "]";
      const YAML::Node entry = child[index];
      child.reset(entry);
    }
    if (last) {
      if (child.IsMap()) {
        throw ConfigError(prefix + where + " is a mapping: set one of its keys");
      }
      if (child.IsSequence() && !value.IsSequence()) {
        throw ConfigError(prefix + where + " is a list: give [a, b, ...] or set one entry as " +
                          where + "[N]");
      }
      child = value;  // yaml-cpp: writes through to the entry of `node`
    }
    node.reset(child);  // rebinds (operator= would overwrite the tree)
  }
}

}  // namespace

void ApplyOverrides(YAML::Node root, const std::string& file,
                    const std::vector<std::string>& assignments, bool create_missing) {
  for (const std::string& a : assignments) ApplyOverride(root, file, a, create_missing);
}

YAML::Node LoadWithOverrides(const std::string& path, const std::vector<std::string>& assignments,
                             bool create_missing) {
  YamlReader probe = YamlReader::FromFile(path, nullptr);
  (void)probe;  // FromFile gives the file's error messages (missing file, syntax, not a map)
  YAML::Node root = YAML::LoadFile(path);
  ApplyOverrides(root, path, assignments, create_missing);
  return root;
}

}  // namespace wbcd
