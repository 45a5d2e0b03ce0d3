#include "wbc/dynamics/workspace.h"

namespace wbc {

Workspace::Workspace(const Model& model)
    : num_bodies(model.num_bodies()),
      nv(model.nv()),
      nq(model.nq()),
      parent(static_cast<std::size_t>(model.num_bodies())),
      v_index(static_cast<std::size_t>(model.num_bodies())),
      v_parent(static_cast<std::size_t>(model.nv()), -1),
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
      M_ltl(Eigen::MatrixXd::Zero(model.nv(), model.nv())),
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
  // The tree of velocity coordinates: the base's chain, then each joint below its parent body's
  // last coordinate (a body's coordinates are consecutive, parents come first).
  for (int d = 1; d < kBaseNv; ++d) v_parent[static_cast<std::size_t>(d)] = d - 1;
  for (int i = 1; i < num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int p = parent[k];
    const int parent_last = p == 0 ? kBaseNv - 1 : v_index[static_cast<std::size_t>(p)];
    v_parent[static_cast<std::size_t>(v_index[k])] = parent_last;
  }
  std::vector<std::vector<int>> subtree(static_cast<std::size_t>(nv));
  for (int a = 0; a < nv; ++a) {
    for (int k = a; k >= 0; k = v_parent[static_cast<std::size_t>(k)]) {
      subtree[static_cast<std::size_t>(k)].push_back(a);
    }
  }
  v_subtree_begin.assign(1, 0);
  for (const auto& s : subtree) {
    v_subtree.insert(v_subtree.end(), s.begin(), s.end());
    v_subtree_begin.push_back(static_cast<int>(v_subtree.size()));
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
