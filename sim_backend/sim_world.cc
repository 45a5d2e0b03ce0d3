#include "sim_backend/sim_world.h"

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "wbc/errors.h"

namespace wbcd::sim {

namespace {

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

// Pose of a shape given in the body frame B, as a child of the link frame L (the collider's
// frame: Bullet's link frames sit at the CoM on principal axes).
btTransform ChildInLinkFrame(const BulletLinkFrame& frame, const Eigen::Matrix3d& R_BS,
                             const Eigen::Vector3d& p_BS) {
  const Eigen::Matrix3d R_LB = frame.X_BL.rotation().transpose();
  const Eigen::Matrix3d R_LS = R_LB * R_BS;
  const Eigen::Vector3d p_LS = R_LB * (p_BS - frame.X_BL.translation());
  const Eigen::Quaterniond quat(R_LS);
  return btTransform(btQuaternion(quat.x(), quat.y(), quat.z(), quat.w()), ToBt(p_LS));
}

void CheckPositive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw wbc::ConfigError(std::string("sim world: ") + name + " must be positive and finite");
  }
}

}  // namespace

SimWorld::SimWorld(const wbc::Model& model, const SimWorldParams& params)
    : model_(model), params_(params), builder_(model) {
  CheckPositive(params.time_step_s, "time_step_s");
  CheckPositive(params.wheel_radius_m, "wheel_radius_m");
  CheckPositive(params.wheel_width_m, "wheel_width_m");
  if (!(params.wheel_friction >= 0.0) || !(params.wheel_rolling_friction >= 0.0) ||
      params.solver_iterations < 1) {
    throw wbc::ConfigError("sim world: negative friction or fewer than one solver iteration");
  }
  collision_config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                      solver_.get(), collision_config_.get());
  world_->setGravity(ToBt(params.gravity_W));
  world_->getSolverInfo().m_numIterations = params.solver_iterations;

  // Ground: friction 1 so that the product rule leaves the wheel's coefficient.
  ground_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0);
  ground_ = std::make_unique<btCollisionObject>();
  ground_->setCollisionShape(ground_shape_.get());
  ground_->setFriction(1.0);
  ground_->setRollingFriction(0.0);
  world_->addCollisionObject(ground_.get(), btBroadphaseProxy::StaticFilter,
                             btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);

  mb_ = builder_.Build();
  world_->addMultiBody(mb_.get());

  // A compound shape only where the collider is offset from the link frame: Bullet's compound
  // algorithm fills a local btManifoldArray (a heap allocation) on every step it collides.
  auto add_collider = [&](int body, std::unique_ptr<btCollisionShape> child,
                          const btTransform& X_LS) {
    btCollisionShape* shape = child.get();
    shapes_.push_back(std::move(child));
    const bool offset = !(X_LS.getOrigin().fuzzyZero() &&
                          X_LS.getRotation().angle(btQuaternion::getIdentity()) < 1e-12);
    if (offset) {
      auto compound = std::make_unique<btCompoundShape>();
      compound->addChildShape(X_LS, shape);
      shape = compound.get();
      shapes_.push_back(std::move(compound));
    }
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb_.get(), body - 1);
    col->setCollisionShape(shape);
    world_->addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter,
                               btBroadphaseProxy::AllFilter);
    if (body == 0) {
      mb_->setBaseCollider(col.get());
    } else {
      mb_->getLink(body - 1).m_collider = col.get();
    }
    btMultiBodyLinkCollider* raw = col.get();
    colliders_.push_back(std::move(col));
    return raw;
  };

  add_collider(0, std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(0.5 * params.base_box_m))),
               ChildInLinkFrame(builder_.link_frame(0), Eigen::Matrix3d::Identity(),
                                Eigen::Vector3d::Zero()));
  for (int k = 0; k < kNumWheels; ++k) {
    const int body = model.FindJoint(params.wheel_joints[static_cast<std::size_t>(k)]);
    if (body <= 0) {
      throw wbc::ConfigError("sim world: no wheel joint '" +
                             params.wheel_joints[static_cast<std::size_t>(k)] + "' in " +
                             model.source());
    }
    const wbc::Body& b = model.bodies()[static_cast<std::size_t>(body)];
    // btCylinderShape's axis is y; turn it onto the wheel's joint axis.
    const Eigen::Matrix3d R_BS =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), b.axis_B).toRotationMatrix();
    btMultiBodyLinkCollider* col =
        add_collider(body,
                     std::make_unique<btCylinderShape>(btVector3(
                         params.wheel_radius_m, 0.5 * params.wheel_width_m, params.wheel_radius_m)),
                     ChildInLinkFrame(builder_.link_frame(body), R_BS, Eigen::Vector3d::Zero()));
    col->setFriction(params.wheel_friction);
    col->setRollingFriction(params.wheel_rolling_friction);
    col->setSpinningFriction(0.0);
    wheel_colliders_[static_cast<std::size_t>(k)] = col;
    wheel_links_[static_cast<std::size_t>(k)] = body - 1;
  }
  tau_ = Eigen::VectorXd::Zero(model.num_joints());
  SetState(model.NeutralConfiguration(), Eigen::VectorXd::Zero(model.nv()));
}

SimWorld::~SimWorld() {
  // The world touches its objects' broadphase proxies when it is destroyed: detach them first.
  for (auto& col : colliders_) world_->removeCollisionObject(col.get());
  world_->removeCollisionObject(ground_.get());
  world_->removeMultiBody(mb_.get());
}

void SimWorld::SetState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  if (q.size() != model_.nq() || v.size() != model_.nv() || !q.allFinite() || !v.allFinite()) {
    throw wbc::ConfigError("sim world: SetState needs finite q (nq) and v (nv)");
  }
  builder_.SetState(q, v, mb_.get());
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  mb_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  mb_->clearForcesAndTorques();
  world_->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
      ground_->getBroadphaseHandle(), dispatcher_.get());
  steps_ = 0;
  // Contacts at the new state, so that the first Read already knows them (no impulses yet:
  // touching is decided by distance alone).
  world_->performDiscreteCollisionDetection();
  UpdateContacts();
}

void SimWorld::GetState(Eigen::VectorXd* q, Eigen::VectorXd* v) const noexcept {
  builder_.GetState(*mb_, q, v);
}

void SimWorld::SetJointTorques(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept {
  if (tau.size() == tau_.size()) tau_ = tau;
}

void SimWorld::Step() noexcept {
  // Bullet clears the joint torques inside every stepSimulation: apply them each time.
  for (int i = 1; i < model_.num_bodies(); ++i) {
    const int v_index = model_.bodies()[static_cast<std::size_t>(i)].v_index;
    mb_->addJointTorque(i - 1, tau_(v_index - 6));
  }
  world_->stepSimulation(params_.time_step_s, 0, params_.time_step_s);
  ++steps_;
  UpdateContacts();
}

void SimWorld::UpdateContacts() noexcept {
  contacts_ = {};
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
        // A manifold keeps points up to the breaking threshold (a few cm): only touching ones
        // or ones that carried impulse count.
        if (pt.getDistance() > 1e-4 && pt.getAppliedImpulse() <= 0.0) continue;
        c.in_contact = true;
        c.normal_force_n += pt.getAppliedImpulse() / params_.time_step_s;
        c.min_distance_m = std::min(c.min_distance_m, static_cast<double>(pt.getDistance()));
      }
    }
  }
}

}  // namespace wbcd::sim
