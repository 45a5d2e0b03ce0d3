#pragma once
// The in-memory CAN rig (tools/rig/in_memory_rig.h) on the repository's config/: what the CAN
// backend's and the RT loop's tests start from.

#include <string>
#include <vector>

#include "tools/rig/in_memory_rig.h"

namespace wbcd::test {

class CanRigFixture : public rig::InMemoryCanRig {
 public:
  /// `overrides` apply to config/wbcd.yaml, `can_overrides` to the CAN map.
  explicit CanRigFixture(const std::vector<std::string>& overrides = {},
                         const std::vector<std::string>& can_overrides = {})
      : InMemoryCanRig(std::string(WBCD_SOURCE_DIR) + "/config/", overrides, can_overrides) {}
};

}  // namespace wbcd::test
