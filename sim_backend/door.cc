#include "sim_backend/door.h"

#include <BulletCollision/CollisionShapes/btBoxShape.h>

#include <algorithm>

namespace wbcd::sim {

Door::Door(const DoorParams& p, btMultiBodyDynamicsWorld* world, int group, int mask)
    : params_(p), world_(world) {
  const double a = p.panel_length_m, b = p.thickness_m, c = p.panel_height_m;
  // Uniform box about its centre, axes x along the panel, y across, z up [kg m^2].
  const btVector3 inertia(p.mass_kg / 12.0 * (b * b + c * c), p.mass_kg / 12.0 * (a * a + c * c),
                          p.mass_kg / 12.0 * (a * a + b * b));
  mb_ = std::make_unique<btMultiBody>(1, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true,
                                      /*canSleep=*/false);
  // Base frame: on the hinge axis at the centre height, x along the closed panel. Bullet's
  // rotParentToThis is the rotation from the parent frame to the link frame (identity here: the
  // link frame is the base frame turned about z by the joint angle).
  mb_->setBasePos(btVector3(p.hinge_xy.x(), p.hinge_xy.y(), p.center_z_m()));
  mb_->setWorldToBaseRot(btQuaternion(btVector3(0, 0, 1), -p.closed_yaw_rad));
  mb_->setupRevolute(0, p.mass_kg, inertia, -1, btQuaternion::getIdentity(), btVector3(0, 0, 1),
                     btVector3(0, 0, 0), btVector3(0.5 * a, 0, 0),
                     /*disableParentCollision=*/true);
  mb_->finalizeMultiDof();
  mb_->setLinearDamping(0.0);
  mb_->setAngularDamping(0.0);
  mb_->setMaxCoordinateVelocity(1e4);
  mb_->setCanSleep(false);
  world_->addMultiBody(mb_.get());

  auto box = std::make_unique<btBoxShape>(btVector3(0.5 * a, 0.5 * b, 0.5 * c));
  // btBoxShape keeps its collision margin (default 0.04 m) inside the half extents: a thinner
  // panel would get negative inner dimensions. A quarter of the thinnest extent at most.
  box->setMargin(std::min(box->getMargin(), 0.25 * std::min({a, b, c})));
  shape_ = std::move(box);
  collider_ = std::make_unique<btMultiBodyLinkCollider>(mb_.get(), 0);
  collider_->setCollisionShape(shape_.get());
  collider_->setFriction(p.friction);
  collider_->setRollingFriction(0.0);
  collider_->setUserIndex(static_cast<int>(ContactObject::kDoor));
  world_->addCollisionObject(collider_.get(), group, mask);
  mb_->getLink(0).m_collider = collider_.get();
  Reset();
}

Door::~Door() {
  world_->removeCollisionObject(collider_.get());
  world_->removeMultiBody(mb_.get());
}

void Door::Reset() noexcept {
  mb_->setJointPos(0, 0.0);
  mb_->setJointVel(0, 0.0);
  mb_->clearForcesAndTorques();
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  mb_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
}

void Door::ApplyTorques() noexcept {
  const double tau = -params_.stiffness_nm_per_rad * angle_rad() -
                     params_.damping_nms_per_rad * rate_rad_s() + external_torque_nm_;
  mb_->addJointTorque(0, tau);
}

}  // namespace wbcd::sim
