#include "wbc/dynamics/kinematics.h"

#include <cmath>

namespace wbc {

namespace {

// X_PJ * X_J(q); `aligned` says that X_PJ has no rotation, which saves a 3x3 product.
RigidTransform Placement(const Body& body, double q, bool aligned) {
  if (body.joint_type == JointType::kPrismatic) {
    return RigidTransform(body.X_PJ.rotation(),
                          body.X_PJ.translation() + body.X_PJ.rotation() * (body.axis_B * q));
  }
  // Rodrigues' formula for a rotation by q about the unit axis a: I + s S(a) + (1 - c) S(a)^2.
  const Eigen::Vector3d& a = body.axis_B;
  const double s = std::sin(q);
  const double c = std::cos(q);
  const double t = 1.0 - c;
  Eigen::Matrix3d R_J;
  R_J << c + t * a.x() * a.x(), t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), c + t * a.y() * a.y(), t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), c + t * a.z() * a.z();
  if (aligned) return RigidTransform(R_J, body.X_PJ.translation());
  return RigidTransform(body.X_PJ.rotation() * R_J, body.X_PJ.translation());
}

}  // namespace

RigidTransform JointPlacement(const Body& body, double q) noexcept {
  return Placement(body, q, false);
}

RigidTransform BasePose(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  const Eigen::Quaterniond quat(q(6), q(3), q(4), q(5));  // stored x y z w
  return RigidTransform(quat.normalized().toRotationMatrix(), q.head<3>());
}

void UpdateParentPlacements(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            Workspace* ws) noexcept {
  const std::vector<Body>& bodies = model.bodies();
  ws->X_PB[0] = BasePose(q);
  for (int i = 1; i < ws->num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body& b = bodies[k];
    ws->X_PB[k] = Placement(b, q(b.q_index), ws->joint_frame_aligned[k] != 0);
  }
}

void ForwardKinematics(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       Workspace* ws) noexcept {
  UpdateParentPlacements(model, q, ws);
  ws->X_WB[0] = ws->X_PB[0];
  // The base's velocity is its body twist, so its six world subspace columns are W_X_B.
  ws->S_W.leftCols<6>() = MotionTransformMatrix(ws->X_WB[0]);
  for (int i = 1; i < ws->num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ws->X_WB[k] = ws->X_WB[static_cast<std::size_t>(ws->parent[k])] * ws->X_PB[k];
    ws->S_W.col(ws->v_index[k]) = MotionToParent(ws->X_WB[k], ws->S[k]);
  }
}

void ForwardKinematics(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v, Workspace* ws) noexcept {
  ForwardKinematics(model, q, ws);
  ws->V[0] = v.head<6>();
  ws->A_bias[0].setZero();
  for (int i = 1; i < ws->num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto p = static_cast<std::size_t>(ws->parent[k]);
    const Vector6d vJ = ws->S[k] * v(ws->v_index[k]);
    ws->V[k] = MotionToChild(ws->X_PB[k], ws->V[p]) + vJ;
    // RBDA eq. (5.7): a_i = iX_p a_p + c_i, c_i = v_i x S_i qd_i (S_i constant in body coords).
    ws->A_bias[k] = MotionToChild(ws->X_PB[k], ws->A_bias[p]) + MotionCross(ws->V[k], vJ);
  }
}

}  // namespace wbc
