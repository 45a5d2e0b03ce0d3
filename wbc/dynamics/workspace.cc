#include "wbc/dynamics/workspace.h"

namespace wbc {

Workspace::Workspace(const Model& model)
    : num_bodies(model.num_bodies()),
      nv(model.nv()),
      nq(model.nq()),
      parent(static_cast<std::size_t>(model.num_bodies())),
      v_index(static_cast<std::size_t>(model.num_bodies())),
      inertia(static_cast<std::size_t>(model.num_bodies())),
      S(static_cast<std::size_t>(model.num_bodies()), Vector6d::Zero()),
      in_quadruped(static_cast<std::size_t>(model.num_bodies()), 0),
      joint_frame_aligned(static_cast<std::size_t>(model.num_bodies()), 0),
      quadruped_mixed(static_cast<std::size_t>(model.num_bodies()), 0),
      X_PB(static_cast<std::size_t>(model.num_bodies())),
      X_WB(static_cast<std::size_t>(model.num_bodies())),
      V(static_cast<std::size_t>(model.num_bodies()), Vector6d::Zero()),
      A_bias(static_cast<std::size_t>(model.num_bodies()), Vector6d::Zero()),
      S_W(Matrix6Xd::Zero(6, model.nv())),
      Ic(static_cast<std::size_t>(model.num_bodies())),
      Ic_quad(static_cast<std::size_t>(model.num_bodies())),
      M(Eigen::MatrixXd::Zero(model.nv(), model.nv())),
      M_quad(Eigen::MatrixXd::Zero(model.nv(), model.nv())),
      M_llt(model.nv()),
      rnea_V(static_cast<std::size_t>(model.num_bodies()), Vector6d::Zero()),
      rnea_A(static_cast<std::size_t>(model.num_bodies()), Vector6d::Zero()),
      rnea_F(static_cast<std::size_t>(model.num_bodies()), Vector6d::Zero()),
      tau(Eigen::VectorXd::Zero(model.nv())),
      nle(Eigen::VectorXd::Zero(model.nv())),
      g(Eigen::VectorXd::Zero(model.nv())),
      vd(Eigen::VectorXd::Zero(model.nv())) {
  for (int i = 0; i < num_bodies; ++i) {
    const Body& b = model.bodies()[static_cast<std::size_t>(i)];
    const auto k = static_cast<std::size_t>(i);
    parent[k] = b.parent;
    v_index[k] = b.v_index;
    inertia[k] = RigidBodyInertia::FromSpatialInertia(b.inertia);
    if (i > 0) {
      if (b.joint_type == JointType::kPrismatic) {
        S[k].tail<3>() = b.axis_B;
      } else {
        S[k].head<3>() = b.axis_B;
      }
    }
    in_quadruped[k] = b.group == BodyGroup::kQuadruped ? 1 : 0;
    joint_frame_aligned[k] = b.X_PJ.rotation() == Eigen::Matrix3d::Identity() ? 1 : 0;
  }
  // A quadruped body with a non-quadruped descendant has a different quadruped composite.
  for (int i = num_bodies - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const auto p = static_cast<std::size_t>(parent[k]);
    if ((!in_quadruped[k] || quadruped_mixed[k]) && in_quadruped[p]) quadruped_mixed[p] = 1;
  }
  // Factor once so that the LLT's internal storage exists before any hot call.
  M_llt.compute(Eigen::MatrixXd::Identity(nv, nv));
}

}  // namespace wbc
