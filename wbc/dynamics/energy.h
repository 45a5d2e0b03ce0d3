#pragma once
// Kinetic and potential energy of the tree (RBDA eq. 2.74 per body, summed).

#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

/// T = 1/2 sum v_i' I_i v_i = 1/2 v' M v [J]. Needs ForwardKinematics(q, v).
double KineticEnergy(const Model& model, const Workspace& ws) noexcept;

/// U = -sum m_i g . p_WCi [J], zero at the world origin height. Needs the placements.
double PotentialEnergy(const Model& model, const Workspace& ws) noexcept;

}  // namespace wbc
