#pragma once
// `--set key.path=value` overrides of a YAML document (wbcd, wbcd-sim and the tools that read the
// configuration, the CAN map or a scenario). An override replaces the value of a key that already
// exists in the file; it is applied to the parsed document before the strict reader sees it, so the
// value goes through the same validation as the file's (range, type, unknown keys). A key the file
// lacks, a non-scalar target or a malformed assignment is a wbc::ConfigError naming the assignment.
// A list entry is addressed by its index or, in a list of maps, by its `name` (`bumps.0.height_m`,
// `controller.tasks.posture.weight`).

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace wbcd {

/// Applies "a.b.c=value" assignments to `root` (a mapping loaded from `file`, named in errors).
void ApplyOverrides(YAML::Node root, const std::string& file,
                    const std::vector<std::string>& assignments);

/// Loads `path` (the strict reader's file errors: missing file, syntax, not a mapping) and
/// applies the assignments.
YAML::Node LoadWithOverrides(const std::string& path, const std::vector<std::string>& assignments);

}  // namespace wbcd
