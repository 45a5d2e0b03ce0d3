#pragma once
// MultiBodyBuilder: the Bullet btMultiBody (double precision, Featherstone) of a wbc::Model,
// and the explicit map between wbc's state conventions and Bullet's.
//
// Bullet puts each link frame L at the link's centre of mass on its principal axes
// (docs/dynamics.md, "Bullet backend"); wbc's body frame B is the joint frame. For each
// body the builder keeps X_BL (R_BL: principal axes in B, p_BL: CoM in B) and builds the joints
// with the formula of Bullet's URDF importer (URDF2Bullet.cpp), from the parent's link frame Lp:
//   rotParentToThis      = R_L,Lp = R_BL' R_PJ' R_PLp     (q = 0)
//   jointAxis            = R_BL' axis_B
//   parentComToThisPivot = R_PLp' (p_PJ - p_PLp)           (in Lp)
//   thisPivotToThisCom   = R_BL' p_BL                      (in L)
// State map (wbc -> Bullet), with X_WL0 = X_WB0 X_BL0 for the base:
//   base position   = p_WL0 = p_WB + R_WB p_BL0
//   world-to-base   = quaternion of R_WL0'
//   base omega      = R_WB w_WB_B                         (world)
//   base velocity   = R_WB (v_WBo_B + w_WB_B x p_BL0)      (CoM velocity, world)
//   joint q, qd     = the same numbers (same axis sign, same zero).
// Bullet's articulated-body forward dynamics returns [wd_W; a_WL0o_W (classical); qdd]; the
// inverse map to wbc's vd = d/dt [w_B; v_B; qd] is AccelerationFromBullet.

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "wbc/model.h"
#include "wbc/spatial/rigid_transform.h"

static_assert(sizeof(btScalar) == 8, "sim_backend needs double-precision Bullet (bullet-float64)");

namespace wbcd::sim {

/// Bullet's link frame of one body: centre of mass on principal axes.
struct BulletLinkFrame {
  wbc::RigidTransform X_BL;           ///< pose of the link frame L in the body frame B
  Eigen::Vector3d principal_inertia;  ///< diagonal inertia about the CoM in L [kg m^2]
};

class MultiBodyBuilder {
 public:
  /// Computes the link frames from the model's inertias. Throws wbc::ConfigError for joint
  /// types Bullet lacks.
  explicit MultiBodyBuilder(const wbc::Model& model);
  /// The same with every body's inertia (body order, body frames) replaced by `inertias`: a
  /// plant that differs from the model (plant.h). The joints and frames stay the model's.
  MultiBodyBuilder(const wbc::Model& model, std::vector<wbc::SpatialInertia> inertias);

  /// A new floating-base btMultiBody: links in body order (Bullet link i-1 = body i), no sleeping,
  /// linear and angular damping 0 (Bullet's default 0.04 is removed), coordinate velocity clamp
  /// raised to 1e4 and the gyroscopic term on. No colliders.
  std::unique_ptr<btMultiBody> Build() const;

  const BulletLinkFrame& link_frame(int body) const {
    return frames_.at(static_cast<std::size_t>(body));
  }

  /// Writes the wbc state q (dim nq), v (dim nv) into `mb` (positions, velocities, caches).
  void SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& v, btMultiBody* mb) const;

  /// Reads the wbc state back from `mb` (the inverse of SetState).
  void GetState(const btMultiBody& mb, Eigen::VectorXd* q, Eigen::VectorXd* v) const;

  /// Converts Bullet's acceleration output (6 + dofs: wd_W, classical base-CoM acceleration in
  /// world, qdd) at state (q, v) into wbc's vd (dim nv).
  Eigen::VectorXd AccelerationFromBullet(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                         const btScalar* bullet_acc) const;

 private:
  const wbc::Model& model_;
  std::vector<wbc::SpatialInertia> inertias_;  // of the multibody built, body order
  std::vector<BulletLinkFrame> frames_;
};

/// Bullet's forward dynamics with no contacts: holds a btMultiBody and its scratch arrays.
class BulletForwardDynamics {
 public:
  explicit BulletForwardDynamics(const wbc::Model& model);

  /// vd (wbc convention, dim nv) from Bullet's articulated-body algorithm
  /// (btMultiBody::computeAccelerationsArticulatedBodyAlgorithmMultiDof, dt = 0) for joint
  /// torques tau (dim nv, the first six must be zero: the base is unactuated) and gravity
  /// gravity_W [m/s^2], applied as m_i g at each link's CoM.
  Eigen::VectorXd Compute(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                          const Eigen::VectorXd& tau, const Eigen::Vector3d& gravity_W);

  const MultiBodyBuilder& builder() const { return builder_; }
  btMultiBody* multibody() { return mb_.get(); }

 private:
  const wbc::Model& model_;
  MultiBodyBuilder builder_;
  std::unique_ptr<btMultiBody> mb_;
  btAlignedObjectArray<btScalar> scratch_r_;
  btAlignedObjectArray<btVector3> scratch_v_;
  btAlignedObjectArray<btMatrix3x3> scratch_m_;
};

}  // namespace wbcd::sim
