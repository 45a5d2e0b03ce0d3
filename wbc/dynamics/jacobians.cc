#include "wbc/dynamics/jacobians.h"

namespace wbc {

namespace {

// The 3-D velocity terms of body `body` (body coordinates): w, and v at the point p_BQ.
struct PointMotion {
  Eigen::Vector3d w;
  Eigen::Vector3d v;
};

PointMotion MotionAtPoint(const Vector6d& m, const Eigen::Vector3d& p) {
  return {m.head<3>(), m.tail<3>() + m.head<3>().cross(p)};
}

}  // namespace

void FrameJacobian(const Model& /*model*/, const Workspace& ws, int body,
                   const RigidTransform& X_BF, JacobianFrame frame,
                   Eigen::Ref<Matrix6Xd> J) noexcept {
  J.setZero();
  const RigidTransform X_WF = ws.X_WB[static_cast<std::size_t>(body)] * X_BF;
  const Eigen::Vector3d& p_WF = X_WF.translation();
  const Eigen::Matrix3d& R_WF = X_WF.rotation();
  auto fill = [&](int col) {
    const auto s = ws.S_W.col(col);
    switch (frame) {
      case JacobianFrame::kWorld:
        J.col(col) = s;
        break;
      case JacobianFrame::kMixed:
        J.col(col).head<3>() = s.head<3>();
        J.col(col).tail<3>() = s.tail<3>() + s.head<3>().cross(p_WF);
        break;
      case JacobianFrame::kBody:
        J.col(col).head<3>() = R_WF.transpose() * s.head<3>();
        J.col(col).tail<3>() = R_WF.transpose() * (s.tail<3>() + s.head<3>().cross(p_WF));
        break;
    }
  };
  for (int j = body; j > 0; j = ws.parent[static_cast<std::size_t>(j)]) {
    fill(ws.v_index[static_cast<std::size_t>(j)]);
  }
  for (int col = 0; col < 6; ++col) fill(col);
}

Vector6d FrameJdotV(const Model& /*model*/, const Workspace& ws, int body,
                    const RigidTransform& X_BF, JacobianFrame frame) noexcept {
  const auto k = static_cast<std::size_t>(body);
  const Vector6d& a_B = ws.A_bias[k];
  // For a constant X_BF, d/dt of F's coordinates of the body velocity is the spatial
  // acceleration in those coordinates (the v x v term vanishes, RBDA sec. 2.11).
  switch (frame) {
    case JacobianFrame::kWorld:
      return MotionToParent(ws.X_WB[k], a_B);
    case JacobianFrame::kBody:
      return MotionToChild(X_BF, a_B);
    case JacobianFrame::kMixed:
      break;
  }
  // Mixed: angular acceleration in world axes and the classical acceleration of F's origin,
  // a_lin(F) + w x v(F) (RBDA eq. 2.47).
  const Eigen::Vector3d& p = X_BF.translation();
  const PointMotion acc = MotionAtPoint(a_B, p);
  const PointMotion vel = MotionAtPoint(ws.V[k], p);
  const Eigen::Matrix3d& R = ws.X_WB[k].rotation();
  Vector6d out;
  out.head<3>() = R * acc.w;
  out.tail<3>() = R * (acc.v + vel.w.cross(vel.v));
  return out;
}

void PointJacobian(const Model& /*model*/, const Workspace& ws, int body,
                   const Eigen::Vector3d& p_BQ,
                   Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> J) noexcept {
  J.setZero();
  const Eigen::Vector3d p_WQ = ws.X_WB[static_cast<std::size_t>(body)] * p_BQ;
  for (int j = body; j > 0; j = ws.parent[static_cast<std::size_t>(j)]) {
    const int col = ws.v_index[static_cast<std::size_t>(j)];
    J.col(col) = ws.S_W.col(col).tail<3>() + ws.S_W.col(col).head<3>().cross(p_WQ);
  }
  for (int col = 0; col < 6; ++col) {
    J.col(col) = ws.S_W.col(col).tail<3>() + ws.S_W.col(col).head<3>().cross(p_WQ);
  }
}

Eigen::Vector3d PointJdotV(const Model& /*model*/, const Workspace& ws, int body,
                           const Eigen::Vector3d& p_BQ) noexcept {
  const auto k = static_cast<std::size_t>(body);
  const PointMotion acc = MotionAtPoint(ws.A_bias[k], p_BQ);
  const PointMotion vel = MotionAtPoint(ws.V[k], p_BQ);
  return ws.X_WB[k].rotation() * (acc.v + vel.w.cross(vel.v));
}

RigidTransform FramePose(const Model& model, const Workspace& ws, int frame_index) noexcept {
  const Frame& f = model.frames()[static_cast<std::size_t>(frame_index)];
  return ws.X_WB[static_cast<std::size_t>(f.body)] * f.X_BF;
}

}  // namespace wbc
