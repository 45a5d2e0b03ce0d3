#pragma once
// `wbcd-model info`: a human-readable and a JSON description of a model, with where it stands in
// the configuration's posture (wbc/dynamics/standing_posture.h).

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <ostream>

#include "wbc/dynamics/standing_posture.h"
#include "wbc/model.h"

namespace wbcd::tools {

/// The JSON document of `wbcd-model info --json` (docs/robot-model.md lists its fields).
/// \param standing the posture figures, or nullptr when no configuration was given.
nlohmann::json ModelInfoJson(const wbc::Model& model, const wbc::StandingPosture* standing);

/// The same facts as a table for people.
void PrintModelInfo(const wbc::Model& model, const wbc::StandingPosture* standing,
                    std::ostream& out);

}  // namespace wbcd::tools
