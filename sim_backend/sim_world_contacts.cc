// SimWorld's readouts: wheel and end-effector contacts from the dispatcher's manifolds, the door
// state, and the terrain height by ray cast.

#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "sim_backend/bullet_convert.h"
#include "sim_backend/door.h"
#include "sim_backend/sim_world.h"

namespace wbcd::sim {

namespace {

// A manifold keeps points up to the breaking threshold (a few cm): only touching ones or ones
// that carried impulse count.
bool Touching(const btManifoldPoint& pt) {
  return pt.getDistance() <= 1e-4 || pt.getAppliedImpulse() > 0.0;
}

}  // namespace

ContactObject SimWorld::Classify(const btCollisionObject* object) const noexcept {
  // The world's objects carry their ContactObject as user index; the robot's colliders keep
  // Bullet's default -1.
  const int index = object->getUserIndex();
  if (index > 0 && index <= static_cast<int>(ContactObject::kWall)) {
    return static_cast<ContactObject>(index);
  }
  return ContactObject::kNone;
}

void SimWorld::UpdateContacts() noexcept {
  contacts_ = {};
  ee_contact_ = {};
  // Normal force per ContactObject on the end effector, and which ones it touches.
  std::array<double, 5> ee_force_by_object{};
  std::array<bool, 5> ee_touch_by_object{};
  const double dt = params_.time_step_s;
  const int n = dispatcher_->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher_->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    for (int k = 0; k < kNumWheels; ++k) {
      const btCollisionObject* wheel = wheel_colliders_[static_cast<std::size_t>(k)];
      if (a != wheel && b != wheel) continue;
      WheelContact& c = contacts_[static_cast<std::size_t>(k)];
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        const btManifoldPoint& pt = manifold->getContactPoint(p);
        if (!Touching(pt)) continue;
        c.in_contact = true;
        c.normal_force_n += pt.getAppliedImpulse() / dt;
        c.min_distance_m = std::min(c.min_distance_m, static_cast<double>(pt.getDistance()));
      }
    }
    if (ee_collider_ != nullptr && (a == ee_collider_ || b == ee_collider_)) {
      // The normal points from body 1 to body 0 and the impulses act on body 0 along +normal
      // and +friction directions: flip them when the end effector is body 1.
      const double sign = a == ee_collider_ ? 1.0 : -1.0;
      const auto object = static_cast<std::size_t>(Classify(a == ee_collider_ ? b : a));
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        const btManifoldPoint& pt = manifold->getContactPoint(p);
        if (!Touching(pt)) continue;
        ee_contact_.in_contact = true;
        ee_touch_by_object[object] = true;
        ee_force_by_object[object] += pt.getAppliedImpulse() / dt;
        ee_contact_.normal_force_n += pt.getAppliedImpulse() / dt;
        ee_contact_.force_W += sign / dt *
                               FromBt(pt.m_normalWorldOnB * pt.getAppliedImpulse() +
                                      pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                      pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2);
      }
    }
  }
  if (ee_contact_.in_contact) {
    std::size_t best = 0;
    for (std::size_t o = 1; o < ee_force_by_object.size(); ++o) {
      if (!ee_touch_by_object[o]) continue;
      if (!ee_touch_by_object[best] || ee_force_by_object[o] > ee_force_by_object[best]) best = o;
    }
    ee_contact_.object = static_cast<ContactObject>(best);
  }
}

double SimWorld::door_angle_rad() const noexcept { return door_ ? door_->angle_rad() : 0.0; }

double SimWorld::door_rate_rad_s() const noexcept { return door_ ? door_->rate_rad_s() : 0.0; }

void SimWorld::SetDoorExternalTorque(double tau_nm) noexcept {
  if (door_) door_->set_external_torque(tau_nm);
}

double SimWorld::TerrainHeight(double x_m, double y_m) const {
  const btVector3 from(x_m, y_m, 100.0), to(x_m, y_m, -1.0);
  btCollisionWorld::ClosestRayResultCallback hit(from, to);
  // Static objects only: not the robot or the door.
  hit.m_collisionFilterGroup = btBroadphaseProxy::DefaultFilter;
  hit.m_collisionFilterMask = btBroadphaseProxy::StaticFilter;
  world_->rayTest(from, to, hit);
  return hit.hasHit() ? hit.m_hitPointWorld.z() : 0.0;
}

}  // namespace wbcd::sim
