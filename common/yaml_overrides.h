#pragma once
// `--set key.path=value` overrides of a YAML document (wbcd, wbcd-sim and the tools that read the
// configuration, the CAN map or a scenario). An override replaces the value of a key; it is
// applied to the parsed document before the strict reader sees it, so the value goes through the
// same validation as the file's (range, type, unknown keys). A path part may index a list,
// `world.bumps[1].height_m` (0-based), or name the entry of a list of maps by its `name` key,
// `controller.tasks.posture.weight`. A malformed assignment, a map as the target, an index past
// the list or a part that is not a map or not a list is a wbc::ConfigError naming the assignment.
//
// Keys the file leaves out: refused (`has no key a.b`) unless `create_missing`, which creates
// them (and the maps, lists and one appended list entry on the way) so that an optional key can
// be set; a created key the schema does not know is then the strict reader's "unknown key", its
// place given as `(--set)` since it has no line (docs/simulation.md, "--set").

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace wbcd {

/// Applies "a.b[i].c=value" assignments to `root` (a mapping loaded from `file`, named in errors).
void ApplyOverrides(YAML::Node root, const std::string& file,
                    const std::vector<std::string>& assignments, bool create_missing = false);

/// Loads `path` (the strict reader's file errors: missing file, syntax, not a mapping) and
/// applies the assignments.
YAML::Node LoadWithOverrides(const std::string& path, const std::vector<std::string>& assignments,
                             bool create_missing = false);

}  // namespace wbcd
