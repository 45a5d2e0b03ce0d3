#include "wbc/dynamics/rnea.h"

#include <limits>

#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/kinematics.h"

namespace wbc {

namespace {

// The gravitational field as a spatial acceleration in the coordinates of body k: a pure
// linear motion vector, so only rotated (RBDA sec. 5.3 uses -a_g at the base).
Vector6d GravityInBody(const Workspace& ws, std::size_t k) {
  Vector6d a_g;
  a_g.head<3>().setZero();
  a_g.tail<3>() = ws.X_WB[k].rotation().transpose() * ws.gravity_W;
  return a_g;
}

// Backward pass of RBDA Table 5.1: tau_i = S_i' f_i, f_parent += pX_i^* f_i. Consumes F.
void BackwardPass(Workspace* ws, std::vector<Vector6d>* F, Eigen::VectorXd* out) {
  for (int i = ws->num_bodies - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    (*out)(ws->v_index[k]) = ws->S[k].dot((*F)[k]);
    (*F)[static_cast<std::size_t>(ws->parent[k])] += ForceToParent(ws->X_PB[k], (*F)[k]);
  }
  out->head<6>() = (*F)[0];
}

}  // namespace

const Eigen::VectorXd& Rnea(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v,
                            const Eigen::Ref<const Eigen::VectorXd>& vd, Workspace* ws) noexcept {
  UpdateParentPlacements(model, q, ws);
  std::vector<Vector6d>& V = ws->rnea_V;
  std::vector<Vector6d>& A = ws->rnea_A;
  std::vector<Vector6d>& F = ws->rnea_F;
  V[0] = v.head<6>();
  // X_PB[0] is X_WB for the base (ws->X_WB is not updated here).
  Vector6d a_g0 = Vector6d::Zero();
  a_g0.tail<3>() = ws->X_PB[0].rotation().transpose() * ws->gravity_W;
  A[0] = vd.head<6>() - a_g0;
  F[0] = ws->inertia[0] * A[0] + ForceCross(V[0], ws->inertia[0] * V[0]);
  for (int i = 1; i < ws->num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto p = static_cast<std::size_t>(ws->parent[k]);
    const int vi = ws->v_index[k];
    const Vector6d vJ = ws->S[k] * v(vi);
    V[k] = MotionToChild(ws->X_PB[k], V[p]) + vJ;
    A[k] = MotionToChild(ws->X_PB[k], A[p]) + ws->S[k] * vd(vi) + MotionCross(V[k], vJ);
    F[k] = ws->inertia[k] * A[k] + ForceCross(V[k], ws->inertia[k] * V[k]);
  }
  BackwardPass(ws, &F, &ws->tau);
  return ws->tau;
}

const Eigen::VectorXd& NonlinearEffectsAtKinematics(const Model& /*model*/,
                                                    Workspace* ws) noexcept {
  std::vector<Vector6d>& F = ws->rnea_F;
  // Base gravity offset a_0 = -a_g propagates to every body as -a_g in its own coordinates.
  for (int i = 0; i < ws->num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vector6d a = ws->A_bias[k] - GravityInBody(*ws, k);
    F[k] = ws->inertia[k] * a + ForceCross(ws->V[k], ws->inertia[k] * ws->V[k]);
  }
  BackwardPass(ws, &F, &ws->nle);
  return ws->nle;
}

const Eigen::VectorXd& NonlinearEffects(const Model& model,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                        Workspace* ws) noexcept {
  ForwardKinematics(model, q, v, ws);
  return NonlinearEffectsAtKinematics(model, ws);
}

const Eigen::VectorXd& GravityAtPlacements(const Model& /*model*/, Workspace* ws) noexcept {
  std::vector<Vector6d>& F = ws->rnea_F;
  for (int i = 0; i < ws->num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    F[k] = ws->inertia[k] * (-GravityInBody(*ws, k));
  }
  BackwardPass(ws, &F, &ws->g);
  return ws->g;
}

const Eigen::VectorXd& Gravity(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                               Workspace* ws) noexcept {
  ForwardKinematics(model, q, ws);
  return GravityAtPlacements(model, ws);
}

const Eigen::VectorXd& ForwardDynamics(const Model& model,
                                       const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& v,
                                       const Eigen::Ref<const Eigen::VectorXd>& tau,
                                       Workspace* ws) noexcept {
  ForwardKinematics(model, q, v, ws);
  CrbaAtPlacements(model, ws);
  NonlinearEffectsAtKinematics(model, ws);
  if (!FactorizeMassMatrix(ws)) {
    ws->vd.setConstant(std::numeric_limits<double>::quiet_NaN());
    return ws->vd;
  }
  ws->vd = tau - ws->nle;
  ws->M_llt.solveInPlace(ws->vd);
  return ws->vd;
}

}  // namespace wbc
