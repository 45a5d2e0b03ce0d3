#include "wbc/dynamics/crba.h"

#include "wbc/dynamics/kinematics.h"

namespace wbc {

namespace {

// Fills column `col` of H above and including row `row0` for the force F = Ic S_i of body i
// walked towards the root (RBDA Table 6.2, inner while loop), symmetric entries included.
void FillBranch(const Workspace& ws, int i, Vector6d F, Eigen::MatrixXd* H) {
  const int vi = ws.v_index[static_cast<std::size_t>(i)];
  int j = i;
  while (ws.parent[static_cast<std::size_t>(j)] > 0) {
    F = ForceToParent(ws.X_PB[static_cast<std::size_t>(j)], F);
    j = ws.parent[static_cast<std::size_t>(j)];
    const int vj = ws.v_index[static_cast<std::size_t>(j)];
    const double Hij = F.dot(ws.S[static_cast<std::size_t>(j)]);
    (*H)(vi, vj) = Hij;
    (*H)(vj, vi) = Hij;
  }
  // j is a child of the base, whose motion subspace is the identity in base coordinates.
  F = ForceToParent(ws.X_PB[static_cast<std::size_t>(j)], F);
  H->block<6, 1>(0, vi) = F;
  H->block<1, 6>(vi, 0) = F.transpose();
}

// The base block is the composite inertia itself (S_0 = I_6); R I R' rounds to a matrix that
// is symmetric only to ~eps, so take its symmetric part to keep M exactly symmetric.
void SetSymmetricBaseBlock(const RigidBodyInertia& Ic0, Eigen::MatrixXd* H) {
  const Matrix6d B = Ic0.Matrix();
  H->topLeftCorner<6, 6>() = 0.5 * (B + B.transpose());
}

}  // namespace

const Eigen::MatrixXd& CrbaAtPlacements(const Model& /*model*/, Workspace* ws) noexcept {
  const int n = ws->num_bodies;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ws->Ic[k] = ws->inertia[k];
    if (ws->quadruped_mixed[k]) ws->Ic_quad[k] = ws->inertia[k];
  }
  ws->M.setZero();
  for (int i = n - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const auto p = static_cast<std::size_t>(ws->parent[k]);
    // All children of i have larger indices: Ic[i] is complete here.
    const Vector6d F = ws->Ic[k] * ws->S[k];
    const int vi = ws->v_index[k];
    ws->M(vi, vi) = F.dot(ws->S[k]);
    FillBranch(*ws, i, F, &ws->M);
    ws->Ic[k].AddToParent(ws->X_PB[k], &ws->Ic[p]);
    // Eq. (4) by-product: the quadruped composite of a mixed parent takes only quadruped
    // children (their own quadruped composite if they are mixed themselves).
    if (ws->quadruped_mixed[p] && ws->in_quadruped[k]) {
      const RigidBodyInertia& child = ws->quadruped_mixed[k] ? ws->Ic_quad[k] : ws->Ic[k];
      child.AddToParent(ws->X_PB[k], &ws->Ic_quad[p]);
    }
  }
  SetSymmetricBaseBlock(ws->Ic[0], &ws->M);

  // Mquad: the quadruped rows and columns of M, except the columns of mixed bodies, which use
  // the quadruped-only composite.
  ws->M_quad = ws->M;
  for (int i = 1; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!ws->in_quadruped[k]) {
      ws->M_quad.row(ws->v_index[k]).setZero();
      ws->M_quad.col(ws->v_index[k]).setZero();
    }
  }
  for (int i = n - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    if (!ws->quadruped_mixed[k]) continue;
    const Vector6d F = ws->Ic_quad[k] * ws->S[k];
    ws->M_quad(ws->v_index[k], ws->v_index[k]) = F.dot(ws->S[k]);
    FillBranch(*ws, i, F, &ws->M_quad);
  }
  if (ws->quadruped_mixed[0]) SetSymmetricBaseBlock(ws->Ic_quad[0], &ws->M_quad);
  return ws->M;
}

const Eigen::MatrixXd& Crba(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            Workspace* ws) noexcept {
  UpdateParentPlacements(model, q, ws);
  return CrbaAtPlacements(model, ws);
}

bool FactorizeMassMatrix(Workspace* ws) noexcept {
  ws->M_llt.compute(ws->M);
  return ws->M_llt.info() == Eigen::Success;
}

}  // namespace wbc
