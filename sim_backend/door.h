#pragma once
// Door: the hinged door of the door world (DoorParams, world_objects.h) in a Bullet world.
//
// A fixed-base btMultiBody whose base frame sits on the hinge axis at the panel's centre height,
// turned to closed_yaw_rad, with one revolute link about z (Bullet link frames sit at the CoM on
// principal axes: the panel box's centre, x along the panel). The joint angle is the door angle
// of DoorParams. Link damping is 0 (Bullet's default 0.04 would add an unmodelled damper), and
// the spring and damper torque is re-applied before every step (Bullet clears joint torques).

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <memory>

#include "sim_backend/world_objects.h"

namespace wbcd::sim {

class Door {
 public:
  /// Builds the door and adds it to `world` (which must outlive it) with collision group
  /// `group` and mask `mask`. Validate(params) first.
  Door(const DoorParams& params, btMultiBodyDynamicsWorld* world, int group, int mask);
  ~Door();
  Door(const Door&) = delete;
  Door& operator=(const Door&) = delete;

  /// Closed and at rest.
  void Reset() noexcept;
  /// Adds the spring, damper and external torque for the next step (call before each step).
  void ApplyTorques() noexcept;
  /// A torque about the hinge's +z axis applied on every following step [N m] (a test push or a
  /// disturbance), 0 by default.
  void set_external_torque(double tau_nm) noexcept { external_torque_nm_ = tau_nm; }

  double angle_rad() const { return mb_->getJointPos(0); }
  double rate_rad_s() const { return mb_->getJointVel(0); }
  const btCollisionObject* collider() const { return collider_.get(); }
  const DoorParams& params() const { return params_; }

 private:
  DoorParams params_;
  btMultiBodyDynamicsWorld* world_;
  std::unique_ptr<btMultiBody> mb_;
  std::unique_ptr<btCollisionShape> shape_;
  std::unique_ptr<btMultiBodyLinkCollider> collider_;
  double external_torque_nm_ = 0.0;
};

}  // namespace wbcd::sim
