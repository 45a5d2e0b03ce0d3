#include "sim_backend/sim_world.h"

#include <BulletCollision/CollisionShapes/btMultiSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "sim_backend/bullet_convert.h"
#include "sim_backend/door.h"
#include "wbc/errors.h"

namespace wbcd::sim {

namespace {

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

// Collision groups beyond Bullet's Default (the robot) and Static (ground, bumps, wall) filters.
// The door collides with everything but the static objects; the end-effector sphere with
// everything but the robot's own colliders.
constexpr int kDoorGroup = 64;
constexpr int kEndEffectorGroup = 128;
constexpr int kDoorMask = btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter;
constexpr int kEndEffectorMask = btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::DefaultFilter;
constexpr int kStaticMask = btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter;

template <typename Params>
void ValidateList(const std::vector<Params>& list, const std::string& name) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    Validate(list[i], name + "[" + std::to_string(i) + "]");
  }
}

void ValidateObjects(const SimWorldParams& p) {
  ValidateList(p.bumps, "bumps");
  ValidateList(p.slopes, "slopes");
  ValidateList(p.steps, "steps");
  ValidateList(p.friction_patches, "friction_patches");
  ValidateList(p.base_pulses, "base_pulses");
  if (p.door) Validate(*p.door, "door");
  if (p.wall) Validate(*p.wall, "wall");
  if (!p.ee_frame.empty()) CheckPositive(p.ee_radius_m, "ee_radius_m");
  if (!(p.ee_friction >= 0.0) || !std::isfinite(p.ee_friction)) {
    throw wbc::ConfigError("sim world: ee_friction must be >= 0 and finite");
  }
}

// A joint limit that Bullet's island solver never drops. btMultiBodyJointLimitConstraint takes
// its island from the colliders of its link and of the link's parent, and a constraint with
// neither (-1) is skipped when the world splits islands: the legs' and most arm links carry no
// collider (docs/robot-model.md, "Collision geometry"), so only the HAA limits (parent: the base)
// acted and the knees folded through their stops. Every link of the robot moves with the base, so
// the base collider's island is the constraint's.
class RobotJointLimit final : public btMultiBodyJointLimitConstraint {
 public:
  using btMultiBodyJointLimitConstraint::btMultiBodyJointLimitConstraint;
  int getIslandIdA() const override { return BaseIsland(); }
  int getIslandIdB() const override { return BaseIsland(); }

 private:
  int BaseIsland() const {
    const btMultiBodyLinkCollider* base = m_bodyA->getBaseCollider();
    return base != nullptr ? base->getIslandTag() : -1;
  }
};

// The plant's inertias (plant.h), checked first: the builder is built before the body runs.
std::vector<wbc::SpatialInertia> CheckedPlantInertias(const wbc::Model& model,
                                                      const SimWorldParams& p) {
  Validate(p.plant);
  return PlantInertias(model, p.plant, p.ee_frame);
}

}  // namespace

SimWorld::SimWorld(const wbc::Model& model, const SimWorldParams& params)
    : model_(model), params_(params), builder_(model, CheckedPlantInertias(model, params)) {
  CheckPositive(params.time_step_s, "time_step_s");
  CheckPositive(params.wheel_radius_m, "wheel_radius_m");
  CheckPositive(params.wheel_width_m, "wheel_width_m");
  if (!(params.wheel_friction >= 0.0) || !(params.wheel_rolling_friction >= 0.0) ||
      params.solver_iterations < 1) {
    throw wbc::ConfigError("sim world: negative friction or fewer than one solver iteration");
  }
  ValidateObjects(params);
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
  ground_->setUserIndex(static_cast<int>(ContactObject::kGround));
  world_->addCollisionObject(ground_.get(), btBroadphaseProxy::StaticFilter, kStaticMask);
  statics_ = std::make_unique<StaticObjects>(params.bumps, params.slopes, params.steps,
                                             params.wall ? &*params.wall : nullptr);
  for (const auto& bump : statics_->bumps()) {
    world_->addCollisionObject(bump.get(), btBroadphaseProxy::StaticFilter, kStaticMask);
  }
  if (statics_->wall() != nullptr) {
    world_->addCollisionObject(statics_->wall(), btBroadphaseProxy::StaticFilter, kStaticMask);
  }
  if (params.door)
    door_ = std::make_unique<Door>(*params.door, world_.get(), kDoorGroup, kDoorMask);

  mb_ = builder_.Build();
  world_->addMultiBody(mb_.get());

  // A compound shape only where the collider is offset from the link frame: Bullet's compound
  // algorithm fills a local btManifoldArray (a heap allocation) on every step it collides.
  auto add_collider = [&](int body, std::unique_ptr<btCollisionShape> child,
                          const btTransform& X_LS, int group = btBroadphaseProxy::DefaultFilter,
                          int mask = btBroadphaseProxy::AllFilter) {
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
    world_->addCollisionObject(col.get(), group, mask);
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
    std::unique_ptr<btCollisionShape> shape;
    if (params.wheel_collider == WheelCollider::kSphere) {
      shape = std::make_unique<btSphereShape>(params.wheel_radius_m);
    } else {
      shape = std::make_unique<btCylinderShape>(
          btVector3(params.wheel_radius_m, 0.5 * params.wheel_width_m, params.wheel_radius_m));
    }
    btMultiBodyLinkCollider* col =
        add_collider(body, std::move(shape),
                     ChildInLinkFrame(builder_.link_frame(body),
                                      params.wheel_collider == WheelCollider::kSphere
                                          ? Eigen::Matrix3d::Identity()
                                          : Eigen::Matrix3d(R_BS),
                                      Eigen::Vector3d::Zero()));
    col->setFriction(params.wheel_friction);
    col->setRollingFriction(params.wheel_rolling_friction);
    col->setSpinningFriction(0.0);
    wheel_colliders_[static_cast<std::size_t>(k)] = col;
    wheel_links_[static_cast<std::size_t>(k)] = body - 1;
  }
  if (!params.ee_frame.empty()) {
    const int frame = model.FindFrame(params.ee_frame);
    if (frame < 0) {
      throw wbc::ConfigError("sim world: ee_frame: no frame '" + params.ee_frame + "' in " +
                             model.source());
    }
    const wbc::Frame& f = model.frames()[static_cast<std::size_t>(frame)];
    if (f.body == 0 || mb_->getLink(f.body - 1).m_collider != nullptr) {
      throw wbc::ConfigError("sim world: ee_frame '" + params.ee_frame +
                             "' is on a body that already has a collider");
    }
    // A sphere offset from the link frame as a one-sphere btMultiSphereShape rather than a
    // compound (whose algorithm allocates on every colliding step). Its margin is the whole
    // radius, so GJK works on the centre point and the contact is exact.
    const BulletLinkFrame& lf = builder_.link_frame(f.body);
    const Eigen::Vector3d p_LE =
        lf.X_BL.rotation().transpose() * (f.X_BF.translation() - lf.X_BL.translation());
    const btVector3 centre = ToBt(p_LE);
    const btScalar radius = params.ee_radius_m;
    auto sphere = std::make_unique<btMultiSphereShape>(&centre, &radius, 1);
    sphere->setMargin(params.ee_radius_m);
    btMultiBodyLinkCollider* col = add_collider(
        f.body, std::move(sphere), btTransform::getIdentity(), kEndEffectorGroup, kEndEffectorMask);
    col->setFriction(params.ee_friction);
    col->setRollingFriction(0.0);
    col->setSpinningFriction(0.0);
    ee_collider_ = col;
  }
  if (params.joint_limits) AddJointLimits();
  tau_ = Eigen::VectorXd::Zero(model.num_joints());
  SetState(model.NeutralConfiguration(), Eigen::VectorXd::Zero(model.nv()));
}

void SimWorld::AddJointLimits() {
  // One unilateral constraint pair per limited joint, solved with the contacts in the same
  // multibody solver (a stiff stop, no spring): the URDF's <limit lower upper>, which
  // wbc::Model keeps (continuous joints, the wheels, have none).
  for (int i = 1; i < model_.num_bodies(); ++i) {
    const wbc::Body& b = model_.bodies()[static_cast<std::size_t>(i)];
    if (!std::isfinite(b.limits.lower) || !std::isfinite(b.limits.upper)) continue;
    auto limit =
        std::make_unique<RobotJointLimit>(mb_.get(), i - 1, b.limits.lower, b.limits.upper);
    world_->addMultiBodyConstraint(limit.get());
    joint_limits_.push_back(std::move(limit));
  }
}

SimWorld::~SimWorld() {
  for (auto& limit : joint_limits_) world_->removeMultiBodyConstraint(limit.get());
  // The world touches its objects' broadphase proxies when it is destroyed: detach them first.
  for (auto& col : colliders_) world_->removeCollisionObject(col.get());
  world_->removeCollisionObject(ground_.get());
  for (const auto& bump : statics_->bumps()) world_->removeCollisionObject(bump.get());
  if (statics_->wall() != nullptr) world_->removeCollisionObject(statics_->wall());
  door_.reset();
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
  if (door_) door_->Reset();
  // Drop the cached manifolds of the teleported robot: their points belong to the old pose.
  for (const auto& col : colliders_) {
    world_->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
        col->getBroadphaseHandle(), dispatcher_.get());
  }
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
    mb_->addJointTorque(i - 1, tau_(v_index - wbc::kBaseNv));
  }
  if (door_) door_->ApplyTorques();
  ApplyBasePulses();
  ApplyFrictionPatches();
  world_->stepSimulation(params_.time_step_s, 0, params_.time_step_s);
  ++steps_;
  UpdateContacts();
}

void SimWorld::ApplyBasePulses() noexcept {
  // A step covers [t, t + dt): it carries a pulse when t is in the pulse's window, judged at the
  // step's middle so that a window on the tick grid gets exactly duration / dt steps whatever
  // the rounding of t. Bullet's base force acts at the base link's frame, the base CoM
  // (multibody_builder.h), so a force at another point adds its moment about that CoM; Bullet
  // clears the forces after every step.
  const double t = time_s() + 0.5 * params_.time_step_s;
  for (const WrenchPulse& p : params_.base_pulses) {
    if (t < p.time_s || t >= p.time_s + p.duration_s) continue;
    const Eigen::Matrix3d R_WL0 = FromBt(mb_->getWorldToBaseRot()).transpose();
    const wbc::RigidTransform& X_BL0 = builder_.link_frame(0).X_BL;
    const Eigen::Matrix3d R_WB = R_WL0 * X_BL0.rotation().transpose();
    // Lever from the base CoM to the point, world frame: R_WB (p_B - p_BL0).
    const Eigen::Vector3d lever_W = R_WB * (p.point_B_m - X_BL0.translation());
    mb_->addBaseForce(ToBt(p.force_W_n));
    mb_->addBaseTorque(ToBt(Eigen::Vector3d(p.torque_W_nm + lever_W.cross(p.force_W_n))));
  }
}

void SimWorld::ApplyFrictionPatches() noexcept {
  // The contact's coefficient is the product of both objects' (the terrain has 1.0) and Bullet
  // recomputes it for every contact point at every collision pass (btManifoldResult), so the
  // wheel's own coefficient, set here before the step, is the one its contacts use.
  if (params_.friction_patches.empty()) return;
  for (btMultiBodyLinkCollider* wheel : wheel_colliders_) {
    const btVector3& c = wheel->getWorldTransform().getOrigin();
    double friction = params_.wheel_friction;
    for (const FrictionPatchParams& patch : params_.friction_patches) {
      if (patch.Contains(c.x(), c.y())) friction = patch.friction;
    }
    wheel->setFriction(friction);
  }
}

}  // namespace wbcd::sim
