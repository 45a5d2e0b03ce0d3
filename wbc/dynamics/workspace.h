#pragma once
// wbc::Workspace: every per-body constant and every intermediate or result of the rigid-body
// algorithms of wbc/dynamics, sized once from a wbc::Model (Pinocchio's Model/Data split;
// docs/architecture.md, "Code conventions"). The algorithms write only into a Workspace and
// never allocate.
//
// Conventions (docs/dynamics.md):
//  - per-body quantities are indexed by body (0 = floating base);
//  - spatial vectors are Featherstone's, angular part first; "body coordinates" means the body
//    frame B (the URDF link frame), origin at the joint;
//  - gravity_W is the gravitational acceleration in world [m/s^2], (0, 0, -9.81) by default.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "wbc/model.h"
#include "wbc/spatial/rigid_body_inertia.h"
#include "wbc/spatial/rigid_transform.h"
#include "wbc/spatial/spatial_algebra.h"

namespace wbc {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct Workspace {
  explicit Workspace(const Model& model);

  int num_bodies = 0;
  int nv = 0;
  int nq = 0;
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};

  // --- Constants of the tree (copied from the Model in the constructor). ---
  std::vector<int> parent;   ///< parent body, -1 for the base
  std::vector<int> v_index;  ///< first velocity coordinate of each body
  /// Parent of each velocity coordinate in the tree of coordinates, -1 for the first (the base's
  /// six form a chain; a joint's parent is its parent body's last coordinate): mass_matrix_ltl.h.
  std::vector<int> v_parent;
  /// The subtree of each velocity coordinate (itself and its descendants, ascending), as
  /// v_subtree[v_subtree_begin[k] .. v_subtree_begin[k + 1]).
  std::vector<int> v_subtree_begin;
  std::vector<int> v_subtree;
  std::vector<RigidBodyInertia> inertia;    ///< body inertia, body coordinates
  std::vector<Vector6d> S;                  ///< joint motion subspace, body coordinates (i >= 1)
  std::vector<unsigned char> in_quadruped;  ///< body belongs to the quadruped set of eq. (4)
  std::vector<unsigned char> joint_frame_aligned;  ///< X_PJ has the identity rotation
  /// The body is in the quadruped set but some of its descendants are not (its quadruped
  /// composite inertia differs from its full one; for TowrISIR only the base).
  std::vector<unsigned char> quadruped_mixed;

  // --- Forward kinematics (ForwardKinematics). ---
  std::vector<RigidTransform> X_PB;  ///< pose of each body in its parent (base: in world)
  std::vector<RigidTransform> X_WB;  ///< pose of each body in world
  std::vector<Vector6d> V;           ///< spatial velocity, body coordinates
  std::vector<Vector6d> A_bias;      ///< spatial acceleration at vd = 0, no gravity, body coords
  Matrix6Xd S_W;                     ///< joint motion subspaces in world coordinates (6 x nv)

  // --- CRBA (Crba). ---
  std::vector<RigidBodyInertia> Ic;       ///< composite inertia of each subtree, body coords
  std::vector<RigidBodyInertia> Ic_quad;  ///< composite of subtree ∩ quadruped (mixed bodies)
  Eigen::MatrixXd M;                      ///< joint-space inertia (nv x nv)
  Eigen::MatrixXd M_quad;                 ///< eq. (4) Mquad (nv x nv)
  Eigen::LLT<Eigen::MatrixXd> M_llt;      ///< Cholesky factor of M (FactorizeMassMatrix)
  Eigen::MatrixXd M_ltl;  ///< M = L' L, L in the lower triangle (FactorizeMassMatrixLtl)

  // --- RNEA (Rnea, NonlinearEffects, Gravity). ---
  std::vector<Vector6d> rnea_V;
  std::vector<Vector6d> rnea_A;
  std::vector<Vector6d> rnea_F;
  Eigen::VectorXd tau;  ///< ID(q, v, vd) (nv)
  Eigen::VectorXd nle;  ///< C(q, v) + G(q) (nv)
  Eigen::VectorXd g;    ///< G(q) (nv)
  Eigen::VectorXd vd;   ///< forward dynamics result (nv)
};

}  // namespace wbc
